"""H10 with its high-pass (seed 4.14-4.15) against the continuous-time responses."""
import numpy as np
import pytest
from scipy.signal import lsim

from hydrodamp_controller.compensator import H10Compensator


def run(comp, y):
    return np.array([comp.step(v) for v in y])


def test_high_pass_step_response_is_exp_decay_and_dc_is_removed():
    dt, f = 0.002, 1.0
    comp = H10Compensator(dt, f)
    comp.set_gains([1.0, 0.0, 0.0], immediately=True)
    comp.step(0.0)
    u = run(comp, np.ones(2000))                       # unit step at t = 0
    t = np.arange(2000) * dt
    assert u == pytest.approx(np.exp(-2 * np.pi * f * t), abs=0.01)
    assert abs(u[-1]) < 1e-4                           # the steady part is gone: the boom's end point is untouched


@pytest.mark.parametrize("dt", [0.002, 0.001, 0.003])
def test_pd_response_matches_the_continuous_transfer_function_at_any_rate(dt):
    """P* HP + D* s/(tau s + 1) HP on a 3 Hz sine, against scipy's lsim of the continuous system."""
    p, d, f_hp = 0.4, 0.02, 1.0
    comp = H10Compensator(dt, f_hp)
    comp.set_gains([p, 0.0, d], immediately=True)
    t = np.arange(int(3.0 / dt)) * dt
    y = np.sin(2 * np.pi * 3.0 * t)
    u = run(comp, y)
    w, tau = 2 * np.pi * f_hp, 1 / (2 * np.pi * 25.0)
    # (p + d s/(tau s+1)) s/(s+w) = s (p (tau s + 1) + d s) / ((s + w)(tau s + 1))
    num = np.polymul([1.0, 0.0], [p * tau + d, p])
    den = np.polymul([1.0, w], [tau, 1.0])
    _, ref, _ = lsim((num, den), y, t)
    late = t > 1.0
    assert np.max(np.abs(u[late] - ref[late])) < 0.03 * np.max(np.abs(ref[late]))


def test_integral_is_high_passed_again_and_new_gains_do_not_jump():
    dt = 0.002
    comp = H10Compensator(dt, 1.0, gain_ramp_s=0.2)
    comp.set_gains([0.5, 0.0, 0.0], immediately=True)
    t = np.arange(1500) * dt
    y = np.sin(2 * np.pi * 2.0 * t)
    u = run(comp, y[:1000])
    comp.set_gains([2.0, 0.0, 0.0])                    # live change, as through the parameter service
    u2 = run(comp, y[1000:])
    step = np.max(np.abs(np.diff(np.concatenate([u[-50:], u2[:150]]))))
    normal = np.max(np.abs(np.diff(u[-200:])))
    assert step < 4.5 * normal                         # ramped: no jump of (2.0 - 0.5) * y
    assert comp.gains[0] == pytest.approx(2.0)         # and the new gain is in force after the ramp
    comp2 = H10Compensator(dt, 1.0)
    comp2.set_gains([0.0, 3.0, 0.0], immediately=True)
    comp2.step(0.0)
    v = run(comp2, np.ones(3000))
    # I* s / (s + w)^2 of a step: 3 t e^(-w t), peak 3 / (w e) at 1/w, and back to zero: a held or
    # drifting input does not hold the boom off (I* / (s + w) alone would settle at 3 / w)
    w = 2 * np.pi
    assert np.max(v) == pytest.approx(3.0 / (w * np.e), rel=0.01)
    assert np.argmax(v) * dt == pytest.approx(1.0 / w, abs=2 * dt)
    assert abs(v[-1]) < 1e-3 * np.max(v)


def test_cutoff_outside_the_sample_band_is_refused():
    with pytest.raises(ValueError, match="hp_cutoff_hz"):
        H10Compensator(0.002, 300.0)


def test_low_pass_passes_the_ride_and_cuts_the_boom_mode_as_the_butterworth_does():
    """Second-order Butterworth at 3 Hz before the HP: |H| = 1/sqrt(1 + (f/f_c)^4) (the bilinear
    design warps it a little at 13 Hz against 500 Hz sampling), starting at rest on a steady signal."""
    dt, f_c = 0.002, 3.0
    t = np.arange(int(6.0 / dt)) * dt
    for f, expected in ((1.5, 1 / np.sqrt(1 + (1.5 / f_c) ** 4)), (13.0, 1 / np.sqrt(1 + (13.0 / f_c) ** 4))):
        with_lp, without = H10Compensator(dt, 0.2, lowpass_hz=f_c), H10Compensator(dt, 0.2)
        for c in (with_lp, without):
            c.set_gains([1.0, 0.0, 0.0], immediately=True)
        y = 5.0 + np.sin(2 * np.pi * f * t)            # a steady 5 MPa plus the oscillation
        late = t > 3.0
        ratio = np.ptp(run(with_lp, y)[late]) / np.ptp(run(without, y)[late])
        assert ratio == pytest.approx(expected, rel=0.03)
    primed = H10Compensator(dt, 1.0, lowpass_hz=f_c)
    primed.set_gains([1.0, 0.0, 0.0], immediately=True)
    assert np.max(np.abs(run(primed, np.full(500, 7.0)))) < 1e-12   # no start-up step from the steady part
    with pytest.raises(ValueError, match="lp_cutoff_hz"):
        H10Compensator(dt, 1.0, lowpass_hz=0.5)        # below the high-pass: nothing would pass
