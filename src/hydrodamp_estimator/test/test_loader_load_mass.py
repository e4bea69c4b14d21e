"""Seed 9.2: the wheel loader's load mass from p_WR and beta_rel, against the simulator's truth."""
import dataclasses
import math

import numpy as np
import pytest

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_estimator.loader_load_mass import (
    LoaderLoadEstimator,
    load_table,
    static_load,
)
from hydrodamp_plant.loader_dynamics import LoaderSimulator

LOADER = load_machine(config_dir() / "wheel_loader.yaml")


@pytest.mark.parametrize("load", [0.0, 2250.0, 4500.0])
def test_at_rest_the_static_balance_gives_the_load(load):
    m = dataclasses.replace(LOADER.with_load(load), drive=dataclasses.replace(LOADER.drive, speed=0.0))
    sim = LoaderSimulator(m, noise=False)
    for _ in range(250):
        sim.step([0.0], 0.002)
    tr = sim.truth().sections[0]
    assert static_load(LOADER, tr.p_wr, tr.angle) == pytest.approx(load, abs=20.0)


def test_the_lookup_table_is_the_formula_between_its_nodes():
    table = load_table(LOADER)
    for p_bar, beta_deg in [(57.0, 70.0), (90.0, 62.5), (30.0, 100.0)]:
        exact = static_load(LOADER, p_bar * 1e5, math.radians(beta_deg))
        assert float(table([[p_bar * 1e5, math.radians(beta_deg)]])[0]) == pytest.approx(exact, abs=15.0)


@pytest.mark.parametrize("load", [0.0, 2250.0, 4500.0])
def test_driving_on_the_rough_road_the_rest_means_find_the_load(load):
    """The ride shakes p_WR by tens of bar; the mean over the lever's rest is the static pressure."""
    sim = LoaderSimulator(LOADER.with_load(load), noise=True, seed=2)
    est = LoaderLoadEstimator(LOADER, 0.002, settle_s=3.0)
    assert est.state.mass == 0.0 and not est.state.settled      # H9 step 1: zero at start-up
    one_sensor = LoaderLoadEstimator(LOADER, 0.002, settle_s=3.0)
    for _ in range(int(8.0 / 0.002)):
        sim.step([0.0], 0.002)
        r = sim.read_sensors()
        beta = sim.measured_angle()
        st = est.step(0.0, float(r.p_wr[0]), beta, float(r.p_wl[0]))
        st1 = one_sensor.step(0.0, float(r.p_wr[0]), beta)
    assert st.settled
    assert st.mass == pytest.approx(load, abs=max(0.05 * load, 50.0))
    # p_WR alone: within 30 % on this road (the rod side's creep, see loader_load_mass)
    assert st1.mass == pytest.approx(load, abs=max(0.3 * load, 300.0))
    # a lever moving holds the estimate
    held = st.mass
    assert est.step(0.5, 200e5, 1.0).mass == held
    assert np.isfinite(held)
