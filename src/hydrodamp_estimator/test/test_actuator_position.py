"""Eq. 6.37-6.40 against analytic compression of a chamber, and the motion-case switching (6.4.2.2)."""
import numpy as np
import pytest

from hydrodamp_estimator.actuator_position import (
    stroke_extension_side,
    stroke_retraction_side,
)
from hydrodamp_estimator.chamber_pressure import MotionCase, check_drop, motion_case

BETA0, KB = 1.45e9, 10.0
A_E, A_R, V_E_MIN, V_R_MAX = 0.0123, 0.0084, 0.7e-3, 0.7e-3 + 0.0084 * 0.48


def closed_chamber_pressure(p0, v0, v):
    """Exact for beta = beta0 + K p: (beta0 + K p) = (beta0 + K p0) (V0 / V)^K."""
    return ((BETA0 + KB * p0) * (v0 / v) ** KB - BETA0) / KB


@pytest.mark.parametrize("side", ["bore", "rod"])
def test_closed_chamber_gives_back_the_motion(side):
    """A 3 Hz, 2 mm oscillation of a closed chamber: the exact pressures in, the motion back out."""
    dt = 1 / 500
    t = np.arange(0, 2, dt)
    x_true = 0.2 + 2e-3 * np.sin(2 * np.pi * 3 * t)
    if side == "bore":
        step, area, vol, p0 = stroke_extension_side, A_E, V_E_MIN + A_E * x_true, 100e5
        v_param = V_E_MIN
    else:
        step, area, vol, p0 = stroke_retraction_side, A_R, V_R_MAX - A_R * x_true, 50e5
        v_param = V_R_MAX
    p = closed_chamber_pressure(p0, vol[0], vol)
    assert np.ptp(p) > 50e5                                     # a stiff chamber: tens of bar
    x = x_true[0]
    est = [x]
    for k in range(1, len(t)):
        x, ok = step(x, 0.0, p[k], p[k - 1], dt, area, v_param, BETA0 + KB * p[k])
        assert ok
        est.append(x)
    # Eq. 6.37 evaluates beta at the new pressure: first order, it drifts by ~1e-5 m per cycle at a
    # 100 bar swing; 5 % of the amplitude after six cycles, 0.02 % of a 0.48 m stroke
    err = np.abs(np.array(est) - x_true)
    assert err.max() < 1e-4
    assert err[: len(t) // 6].max() < 2e-5


def test_flow_at_constant_pressure_moves_the_piston_by_q_over_a():
    q = 40 / 60000
    x, _ = stroke_extension_side(0.1, q, 80e5, 80e5, 0.002, A_E, V_E_MIN, 1.5e9)
    assert x == pytest.approx(0.1 + q * 0.002 / A_E)
    x, _ = stroke_retraction_side(0.1, q, 80e5, 80e5, 0.002, A_R, V_R_MAX, 1.5e9)
    assert x == pytest.approx(0.1 - q * 0.002 / A_R)


def test_positivity_condition_6_40():
    x, ok = stroke_extension_side(0.1, 0.0, -2e9, 0.0, 0.002, A_E, V_E_MIN, 1.5e9)
    assert not ok and x == 0.1


def test_motion_cases_follow_the_seed_switching():
    c = motion_case(0.9, 0.42, MotionCase.STOP_AFTER_LOWER)
    assert c is MotionCase.RAISE
    assert motion_case(0.1, 0.42, c) is MotionCase.STOP_AFTER_RAISE
    c = motion_case(-0.6, 0.42, MotionCase.STOP_AFTER_RAISE)
    assert c is MotionCase.LOWER
    assert motion_case(0.0, 0.42, c) is MotionCase.STOP_AFTER_LOWER


def test_check_path_drop_is_the_open_orifice_never_below_cracking():
    q, a = 45 / 60000, 40e-6
    assert check_drop(q, a, 2e5, 0.7, 870) == pytest.approx(0.5 * 870 * (q / (0.7 * a)) ** 2)
    assert check_drop(q / 10, a, 2e5, 0.7, 870) == 2e5          # a small flow: the valve just cracked
    assert check_drop(-q, a, 2e5, 0.7, 870) == 0.0
