"""Block 1 of seed Fig. 45: spool lag (6.20) and workport flows (6.21-6.23, 6.2) against the simulator."""
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from hydrodamp_common.description import load_machine
from hydrodamp_common.machine import piston_areas
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_estimator.valve_flow import SpoolLag, WorkportFlowModel
from hydrodamp_plant.simulator import Simulator

CONFIG = Path(__file__).resolve().parents[3] / "config"
CRANE = load_machine(CONFIG / "crane.yaml")
CYCLE = load_profiles(CONFIG / "cycles.yaml")["seed_7_1"]


def test_spool_lag_is_the_exact_discretisation_of_eq_6_20():
    dt, w, z = 0.002, 2 * np.pi * 15, 0.85
    lag = SpoolLag(15.0, z, dt, 1)
    y = np.array([lag.step(np.array([1.0]))[0] for _ in range(100)])
    t = dt * np.arange(0, 101)   # scipy's step starts the input at T[0]
    _, y_ref = signal.step(signal.lti([w * w], [1, 2 * z * w, w * w]), T=t)
    assert np.max(np.abs(y - y_ref[1:])) < 1e-6
    assert y[-1] == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("sensors", ["workport", "full"])
@pytest.mark.parametrize("load", [0.0, 1000.0])
def test_workport_flows_match_the_cylinder_flow_in_steady_motion(sensors, load):
    sim = Simulator(CRANE.with_load(load), noise=True)
    flows = WorkportFlowModel(CRANE, 0.002, sensors)
    a_r, a_l = piston_areas(CRANE.sections[1].cylinder)
    rows = []
    for i in range(int(CYCLE.duration / 0.002)):
        cmd = CYCLE.command(i * 0.002, CRANE.section_names)
        sim.step(cmd, 0.002)
        rd, tr = sim.read_sensors(), sim.truth()
        q_r, q_l = flows.step(cmd, rd.p_wr, rd.p_wl, rd.p_supply, rd.p_tank)
        v = tr.sections[1].stroke_rate
        rows.append((sim.time, q_r[1], q_l[1], a_r * v, -a_l * v, flows.p_supply, tr.p_supply))
    r = np.array(rows)
    for t0, t1 in ((1.5, 2.4), (5.5, 7.0)):           # steady lowering, steady raising
        s = (r[:, 0] > t0) & (r[:, 0] < t1)
        assert r[s, 1].mean() == pytest.approx(r[s, 3].mean(), rel=0.05)
        assert r[s, 2].mean() == pytest.approx(r[s, 4].mean(), rel=0.07)
        assert r[s, 5].mean() == pytest.approx(r[s, 6].mean(), abs=3e5)
        assert abs(r[s, 3].mean()) > 20 / 60000       # the boom really moved (> 20 l/min)


def test_unknown_sensor_set_is_refused():
    with pytest.raises(ValueError, match="sensors"):
        WorkportFlowModel(CRANE, 0.002, "psychic")
