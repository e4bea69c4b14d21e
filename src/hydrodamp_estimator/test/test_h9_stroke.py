"""H9 against the simulator's truth on the seed 7.1 cycle, sensor noise on, workport sensors only."""
from pathlib import Path

import numpy as np
import pytest

from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_estimator.h9 import H9Estimator
from hydrodamp_plant.simulator import Simulator

CONFIG = Path(__file__).resolve().parents[3] / "config"
CRANE = load_machine(CONFIG / "crane.yaml")
CYCLE = load_profiles(CONFIG / "cycles.yaml")["seed_7_1"]


@pytest.mark.parametrize("load", [0.0, 500.0, 1000.0])
def test_stroke_error_rms_is_under_2_percent_of_the_stroke(load):
    sim = Simulator(CRANE.with_load(load), noise=True, seed=3)
    h9 = H9Estimator(CRANE, 0.002, "workport")
    err = []
    for i in range(int(CYCLE.duration / 0.002)):
        cmd = CYCLE.command(i * 0.002, CRANE.section_names)
        sim.step(cmd, 0.002)
        rd = sim.read_sensors()
        est = h9.step(rd.p_wr, rd.p_wl, cmd)
        err.append([h9.sections[k].state.x - s.stroke for k, s in enumerate(sim.truth().sections)])
        assert np.all(np.isfinite(est.stroke))
    err = np.array(err)
    for k, s in enumerate(CRANE.sections):
        assert np.sqrt(np.mean(err[:, k] ** 2)) < 0.02 * s.cylinder.stroke, s.name
    # the outer boom travelled 0.13 m down and back: the figure is about a real motion
    assert CYCLE.commands["outer_boom"][:, 1].min() == -1.0
