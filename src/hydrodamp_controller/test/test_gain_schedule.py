"""Gain schedule (seed 4.16): interpolation, clamping, directions, the YAML format and its errors."""
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.interpolate import RegularGridInterpolator

from hydrodamp_common.errors import ConfigError
from hydrodamp_controller.gain_schedule import load_schedule, parse_schedule

CONFIG = Path(__file__).resolve().parents[3] / "config"
SECTIONS = ["main_boom", "outer_boom"]


def example(rng=None):
    rng = rng or np.random.default_rng(1)
    axes = {"load_kg": [0, 500, 1000], "p_raise_bar": [0, 100, 250], "current": [0.0, 0.5, 1.0]}
    shape = (3, 3, 3)
    sec = {"axes": axes,
           "raise": {"P": rng.normal(size=shape).tolist(), "D": rng.normal(size=shape).tolist()},
           "lower": {"P": -1.0, "I": 0.0, "D": 0.25}}
    return {"machine": "atlas_125_class_crane", "feedback": "pressure", "hp_cutoff_hz": 1.0,
            "sections": {"main_boom": sec, "outer_boom": sec}}


def test_inside_the_grid_it_is_multilinear_interpolation():
    data = example()
    s = parse_schedule(data, SECTIONS)
    ax = data["sections"]["outer_boom"]["axes"]
    ref = RegularGridInterpolator((np.array(ax["load_kg"]), np.array(ax["p_raise_bar"]) * 1e5,
                                   np.array(ax["current"])), np.array(data["sections"]["outer_boom"]["raise"]["P"]))
    rng = np.random.default_rng(5)
    for _ in range(50):
        m, p, c = rng.uniform(0, 1000), rng.uniform(0, 250e5), rng.uniform(0, 1)
        gains, inside = s.lookup("outer_boom", c, np.array([m, p, 7e5, c]))
        assert inside
        assert gains[0] == pytest.approx(ref([m, p, c])[0], abs=1e-12)
        assert gains[1] == 0.0                           # I not given: zero


def test_outside_it_clamps_to_the_edge_and_says_so():
    s = parse_schedule(example(), SECTIONS)
    edge, inside_edge = s.lookup("outer_boom", 1.0, np.array([1000.0, 250e5, 0.0, 1.0]))
    out, inside = s.lookup("outer_boom", 1.0, np.array([1800.0, 400e5, 0.0, 1.0]))
    assert inside_edge and not inside
    assert out == pytest.approx(edge)


def test_lower_table_is_chosen_by_a_negative_current():
    s = parse_schedule(example(), SECTIONS)
    gains, _ = s.lookup("main_boom", -0.4, np.array([200.0, 50e5, 0.0, 0.4]))
    assert gains == pytest.approx([-1.0, 0.0, 0.25])


def test_the_written_format_reads_back_the_same_and_config_file_loads():
    s = parse_schedule(example(), SECTIONS)
    again = parse_schedule(yaml.safe_load(s.to_yaml()), SECTIONS)
    pt = np.array([321.0, 77e5, 0.0, 0.3])
    assert again.lookup("outer_boom", 0.3, pt)[0] == pytest.approx(s.lookup("outer_boom", 0.3, pt)[0])
    shipped = load_schedule(CONFIG / "gain_schedule_crane.yaml", SECTIONS)
    assert shipped.feedback == "pressure"


@pytest.mark.parametrize("edit,key,reason", [
    (lambda d: d["sections"]["outer_boom"]["axes"].update(load_kg=[0, 1000, 500]), "sections.outer_boom.axes.load_kg", "increasing"),
    (lambda d: d["sections"]["outer_boom"]["raise"].update(P=[[1, 2], [3, 4]]), "sections.outer_boom.raise.P", "shape"),
    (lambda d: d["sections"]["outer_boom"]["raise"].update(K=1.0), "sections.outer_boom.raise.K", "unknown key; allowed here: D, I, P"),
    (lambda d: d["sections"]["outer_boom"]["axes"].update(speed=[0, 1]), "sections.outer_boom.axes.speed", "unknown axis"),
    (lambda d: d.update(feedback="strain"), "feedback", "must be one of"),
    (lambda d: d["sections"].pop("main_boom"), "sections", "main_boom"),
    (lambda d: d["sections"].update(stick={"axes": {}, "raise": {}, "lower": {}}), "sections.stick", "not a section"),
])
def test_a_malformed_schedule_is_refused_with_key_and_reason(edit, key, reason, tmp_path):
    data = example()
    data["sections"] = {k: yaml.safe_load(yaml.safe_dump(v)) for k, v in data["sections"].items()}
    edit(data)
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as e:
        load_schedule(f, SECTIONS)
    assert e.value.key == key and reason in str(e.value) and str(f) in str(e.value)


def test_broken_yaml_is_refused_with_the_line(tmp_path):
    f = tmp_path / "broken.yaml"
    f.write_text("feedback: pressure\nsections: [\n")
    with pytest.raises(ConfigError, match="line"):
        load_schedule(f, SECTIONS)


def test_the_documented_example_parses_and_gives_the_value_it_claims():
    import re
    text = (Path(__file__).resolve().parents[3] / "docs" / "formats.md").read_text()
    block = re.search(r"```yaml\n(machine: atlas_125_class_crane.*?)```", text, re.S).group(1)
    s = parse_schedule(yaml.safe_load(block), SECTIONS)
    gains, inside = s.lookup("outer_boom", 0.5, np.array([500.0, 175e5, 0.0, 0.5]))
    assert inside and gains[0] == pytest.approx(-0.04)
    assert "-0.04 (a test reads this example from this page" in text


def outer_boom_controller(axes: dict, raise_p, lower_p):
    """A controller on a schedule whose outer boom has one P* table per direction over ``axes``
    (the main boom zero), recovering from the start-up fallback at once."""
    from hydrodamp_controller.controller import DampingController
    from hydrodamp_controller.supervisor import SupervisorConfig
    data = {"feedback": "pressure", "hp_cutoff_hz": 1.0, "sections": {
        "main_boom": {"axes": {}, "raise": {"P": 0.0}, "lower": {"P": 0.0}},
        "outer_boom": {"axes": axes, "raise": {"P": raise_p}, "lower": {"P": lower_p}}}}
    return DampingController(list(SECTIONS), 0.002, parse_schedule(data, SECTIONS),
                             SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0))


def test_angle_axis_uses_the_angle_at_which_the_lever_left_zero():
    import math
    ctl = outer_boom_controller({"angle_deg": [100, 130]}, [-0.01, -0.05], [-0.02, -0.04])
    p = np.array([50e5, 50e5])

    def step(lever, angle_deg):
        ctl.step(np.array([0.0, lever]), p, p, np.zeros(2), stroke=np.zeros(2), estimate_age=0.0,
                 angles=np.array([0.5, math.radians(angle_deg)]))
        return ctl.status[1].gains[0]

    step(0.0, 100.0)
    assert step(1.0, 100.0) == pytest.approx(-0.01)       # raise from 100 deg: its gains at once
    assert step(1.0, 125.0) == pytest.approx(-0.01)       # held while the boom moves
    step(0.0, 130.0)
    assert step(-1.0, 130.0) == pytest.approx(-0.04)      # a new motion (lower) from 130 deg
    ctl.step(np.array([0.0, -1.0]), p, p, np.zeros(2), stroke=np.zeros(2), estimate_age=1.0,
             angles=np.array([0.5, math.radians(130)]))  # the estimate goes stale
    assert "joint angle" in ctl.status[1].reason and "stale" in ctl.status[1].reason


def test_a_motion_from_rest_takes_its_gains_at_once():
    """The lever at rest schedules the table's lowest current; a full-lever raise from there (same
    direction as the last motion) must run its own gains from its first sample, not ramp to them
    over gain_ramp_s - the first 0.2 s hold most of the vibration the gains were tuned on."""
    ctl = outer_boom_controller({"current": [0.8, 1.0]}, [-0.01, -0.06], [-0.02, -0.04])
    p = np.array([50e5, 50e5])

    def step(lever):
        ctl.step(np.array([0.0, lever]), p, p, np.zeros(2))
        return ctl.status[1].gains[0]

    for _ in range(50):
        assert step(0.0) == pytest.approx(-0.01)          # at rest: clamped to the 0.8 row
    assert step(1.0) == pytest.approx(-0.06)              # the raise from rest: its gains at once
    # within a motion a new point is ramped to: from -0.06 towards -0.035 by 1/100 of the way
    assert step(0.9) == pytest.approx(-0.06 + 0.025 / 100, rel=1e-6)
    for _ in range(200):
        step(0.0)
    assert step(1.0) == pytest.approx(-0.06)              # a second raise after a stop: at once too
