"""Seed 6.3's check: poles of the linearised crane with and without the controller."""
import math

import numpy as np
import pytest
import yaml

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_controller.compensator import H10Compensator
from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_tuner.stability import check_point, compensator_state_space

MACHINE = load_machine(resolve_config("crane"))
ANGLES = {"main_boom": math.radians(45), "outer_boom": math.radians(100)}


@pytest.mark.parametrize("lp", [None, 5.0])
def test_compensator_state_space_reproduces_the_recursion(lp):
    dt, gains = 0.002, (-0.05, 0.3, -0.002)
    comp = H10Compensator(dt, 1.0, deadband=0.0, lowpass_hz=lp)
    comp.set_gains(np.array(gains), immediately=True)
    Ac, Bc, Cc, Dc = compensator_state_space(dt, 1.0, gains, lp_cutoff_hz=lp)
    rng = np.random.default_rng(3)
    y = rng.standard_normal(300)
    comp.step(0.0)                       # primes the filters at 0, like the state-space's zero state
    x = np.zeros(len(Bc))
    for yk in y:
        u_ss = Cc @ x + Dc * yk
        x = Ac @ x + Bc * yk
        assert comp.step(yk) == pytest.approx(u_ss, rel=1e-9, abs=1e-12)


def test_zero_gains_are_the_open_loop():
    r = check_point(MACHINE, "outer_boom", 0.0, ANGLES, "raise", (0.0, 0.0, 0.0), 1.0, delay_samples=1)
    assert np.allclose(np.sort(np.abs(r.closed_loop.z)), np.sort(np.abs(r.open_loop.z)))
    assert not r.flagged


def test_a_destabilising_gain_is_caught():
    # positive pressure feedback at a metering lever: more flow as the pressure rises
    r = check_point(MACHINE, "outer_boom", 0.0, ANGLES, "raise", (0.2, 0.0, 0.0), 1.0, delay_samples=1)
    assert not r.stable and r.flagged
    assert r.closed_loop.max_abs > 1.05


@pytest.mark.parametrize("schedule, machine", [("gain_schedule_crane", "crane"),
                                               ("gain_schedule_crane_energy_efficient", "crane_energy_efficient")])
def test_the_shipped_schedule_passes_and_a_flagged_one_is_refused(tmp_path, schedule, machine):
    path = config_dir() / f"{schedule}.yaml"
    m = load_machine(resolve_config(machine))
    load_schedule(path, MACHINE.section_names)          # refuses a flagged point: this one has none
    d = yaml.safe_load(path.read_text())
    points = d["tuning"]["points"]
    checked = [p for p in points if "stability" in p]
    assert len(checked) == len(points) and not any(p["flagged"] for p in checked)
    tuning = d["tuning"]
    for p in points:                                    # the record is true: check the written gains again
        ang = {"main_boom": math.radians(45), "outer_boom": math.radians(p["angle_deg"])}
        g = (p["gains"]["P"], p["gains"].get("I", 0.0), p["gains"]["D"])
        r = check_point(m, "outer_boom", p["load_kg"], ang, p["direction"], g, d["hp_cutoff_hz"],
                        delay_samples=tuning["delay_samples"], lever=p["current"])
        assert not r.flagged, (p["episode"], r.record())
    d["tuning"]["points"][0]["flagged"] = True
    bad = tmp_path / "flagged.yaml"
    bad.write_text(yaml.safe_dump(d))
    with pytest.raises(ConfigError, match=r"tuning.points\[0\].*stability check.*allow_flagged_gains"):
        load_schedule(bad, MACHINE.section_names)
    load_schedule(bad, MACHINE.section_names, allow_flagged=True)
