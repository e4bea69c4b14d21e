"""Orifice law (Eq. 3.16), check and relief valves (6.12), metering maps (7.5.1), counterbalance (6.19)."""
import math

import pytest

from hydrodamp_common.counterbalance_valve import opening_pilot_pressure, opening_target
from hydrodamp_common.orifice import check_valve_flow, orifice_flow, relief_flow
from hydrodamp_common.valve_characteristic import edge_area, open_centre_area

CD, RHO, DPTR = 0.7, 870.0, 0.5e5


@pytest.mark.parametrize("dp_bar", [5, 20, 100, 250])
def test_orifice_matches_turbulent_law(dp_bar):
    a, dp = 20e-6, dp_bar * 1e5
    expected = CD * a * math.sqrt(2 * dp / RHO)
    assert orifice_flow(a, dp, CD, RHO, DPTR) == pytest.approx(expected, rel=0.01)
    assert orifice_flow(a, -dp, CD, RHO, DPTR) == pytest.approx(-expected, rel=0.01)


def test_orifice_is_laminar_near_zero():
    a = 20e-6
    q1 = orifice_flow(a, 100.0, CD, RHO, DPTR)
    q2 = orifice_flow(a, 200.0, CD, RHO, DPTR)
    assert q2 == pytest.approx(2 * q1, rel=1e-3)
    assert orifice_flow(0.0, 1e6, CD, RHO, DPTR) == 0.0


def test_check_valve_blocks_reverse_and_below_cracking():
    assert check_valve_flow(40e-6, -10e5, 2e5, 0.5e5, CD, RHO, DPTR) == 0.0
    assert check_valve_flow(40e-6, 1.9e5, 2e5, 0.5e5, CD, RHO, DPTR) == 0.0
    full = check_valve_flow(40e-6, 10e5, 2e5, 0.5e5, CD, RHO, DPTR)
    assert full == pytest.approx(orifice_flow(40e-6, 10e5, CD, RHO, DPTR))


def test_relief_valve_eq_6_12():
    k = 5 / 60000 / 1e5
    assert relief_flow(k, 260e5, 270e5) == 0.0
    assert relief_flow(k, 280e5, 270e5) == pytest.approx(k * 10e5)


def test_metering_edge_dead_band_polynomial_saturation():
    c = (0.4, 0.6, 0.0, 0.0)
    assert edge_area(0.41, 28e-6, 0.42, 0.87, *c) == 0.0
    assert edge_area(0.95, 28e-6, 0.42, 0.87, *c) == 28e-6
    y = 0.6
    u = (y - 0.42) / (0.87 - 0.42)
    assert edge_area(y, 28e-6, 0.42, 0.87, *c) == pytest.approx(28e-6 * (0.4 * u + 0.6 * u * u))
    assert open_centre_area(0.0, 30e-6, 0.3, 0.8, 0.3, 0.7, 0, 0) == 30e-6
    assert open_centre_area(0.85, 30e-6, 0.3, 0.8, 0.3, 0.7, 0, 0) == 0.0


def test_counterbalance_opens_at_its_pilot_pressure():
    p_in, p_out = 120e5, 3e5
    args = (300e5, 4.0, 1.0, 0.5)
    crack = opening_pilot_pressure(p_in, p_out, *args)
    assert crack == pytest.approx((300e5 + 0.5 * p_out - p_in) / 4)
    assert opening_target(p_in, crack - 1e4, p_out, *args, 40e5) == 0.0
    assert opening_target(p_in, crack + 5e5, p_out, *args, 40e5) == pytest.approx(4 * 5e5 / 40e5)
    assert opening_target(p_in, crack + 50e5, p_out, *args, 40e5) == 1.0
