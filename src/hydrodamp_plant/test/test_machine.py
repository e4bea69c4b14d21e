"""Machine description: loads, converts to SI, and refuses bad files naming key, value and reason."""
import math
from pathlib import Path

import pytest
import yaml

from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.machine import piston_areas, section_geometry

CONFIG = Path(__file__).resolve().parents[3] / "config"


def test_crane_loads_in_si():
    m = load_machine(CONFIG / "crane.yaml")
    assert m.section_names == ["main_boom", "outer_boom"]
    ob = m.section("outer_boom")
    assert ob.cylinder.bore == pytest.approx(0.125)
    assert m.supply.relief_pressure == pytest.approx(270e5)
    assert m.supply.flow == pytest.approx(45 / 60000)
    assert ob.joint.initial == pytest.approx(math.radians(90))
    a_r, a_l = piston_areas(ob.cylinder)
    assert a_r == pytest.approx(math.pi * 0.125 ** 2 / 4)
    assert a_l == pytest.approx(a_r - math.pi * 0.07 ** 2 / 4)
    g = section_geometry(ob)
    assert 1 < math.degrees(g.q_max - g.q_min) < 180


def test_energy_efficient_variant_only_changes_counterbalance():
    base = load_machine(CONFIG / "crane.yaml")
    ee = load_machine(CONFIG / "crane_energy_efficient.yaml")
    for a, b in zip(base.sections, ee.sections):
        assert a.cylinder == b.cylinder and a.valve == b.valve
        assert a.counterbalance != b.counterbalance
    assert ee.sections[1].counterbalance.pilot_ratio > base.sections[1].counterbalance.pilot_ratio


def _write(tmp_path, mutate):
    data = yaml.safe_load((CONFIG / "crane.yaml").read_text())
    mutate(data)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize("mutate, key, reason", [
    (lambda d: d["supply"].__setitem__("flow_lpm", -5), "supply.flow_lpm", "below the allowed range"),
    (lambda d: d["supply"].__setitem__("flow_lpm", "lots"), "supply.flow_lpm", "must be a number"),
    (lambda d: d["supply"].__setitem__("flwo_lpm", 45), "supply.flwo_lpm", "unknown key"),
    (lambda d: d.pop("fluid"), "fluid", "missing"),
    (lambda d: d["sections"][1]["cylinder"].__setitem__("rod_mm", 130), "sections[1].cylinder.rod_mm", "smaller than the bore"),
    (lambda d: d["sections"][1]["joint"].__setitem__("initial_deg", 10), "sections[1].joint.initial_deg", "outside the end stops"),
    (lambda d: d["sections"][0]["valve"]["supply_to_workport"].__setitem__("start", 0.9),
     "sections[0].valve.supply_to_workport.start", "must be below end"),
    (lambda d: d["sections"][0]["valve"]["open_centre"].__setitem__("shape", [0.5, 0.2, 0, 0]),
     "sections[0].valve.open_centre.shape", "sum to 1"),
    (lambda d: d["sections"][0]["cylinder"].__setitem__("stroke_m", 5.0), "cylinder.stroke_m", "widest spread"),
    (lambda d: d["load"].__setitem__("mass_kg", 2000), "load.mass_kg", "above load.max_mass_kg"),
])
def test_bad_description_is_refused_with_key_and_reason(tmp_path, mutate, key, reason):
    p = _write(tmp_path, mutate)
    with pytest.raises(ConfigError) as e:
        load_machine(p)
    assert key in str(e.value) and reason in str(e.value)
    assert str(p) in str(e.value)


def test_malformed_yaml_names_line(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("name: x\nsupply: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML .*line"):
        load_machine(p)
