"""Cost functions on synthetic signals with known values."""
import numpy as np
import pytest

from hydrodamp_tuner.costs import Cost, CostSpec, fft_band, integral_abs, judged_from_t1

T = np.arange(0.0, 10.0, 0.002)


def test_integral_abs_of_a_sine_is_2a_over_pi_per_second():
    y = 3.0 * np.sin(2 * np.pi * 2.0 * T)
    assert integral_abs(T, y, 0.0, 9.0) == pytest.approx(2 * 3.0 / np.pi * 9.0, rel=1e-3)


def test_highpass_removes_a_slow_share_of_g():
    slow = 9.81 * np.cos(0.2 * T)                 # the boom turning: not vibration
    vib = 0.5 * np.sin(2 * np.pi * 3.0 * T)
    j = integral_abs(T, slow + vib, 1.0, 9.0, highpass_hz=0.5)
    assert j == pytest.approx(2 * 0.5 / np.pi * 8.0, rel=0.03)


def test_fft_band_counts_what_is_in_the_band_only():
    inside = np.sin(2 * np.pi * 3.0 * T)
    outside = np.sin(2 * np.pi * 12.0 * T)
    j_in = fft_band(T, inside, 0.0, T[-1], 0.0, 8.0)
    assert fft_band(T, outside, 0.0, T[-1], 0.0, 8.0) < 0.01 * j_in
    assert fft_band(T, 2 * inside, 0.0, T[-1], 0.0, 8.0) == pytest.approx(2 * j_in, rel=1e-6)
    # a sine on a bin: amplitude A spread by the trapezoid over one bin width each side
    assert j_in == pytest.approx(1.0 / T[-1], rel=0.05)


def test_j_psi_is_zero_for_the_reference_itself_and_grows_with_the_oscillation():
    psi1 = 57 + 15 * T + 1.0 * np.exp(-T) * np.sin(2 * np.pi * 3 * T)
    cost = Cost(CostSpec("j_psi"), T, {"psi": psi1}, t_step=0.0)
    smooth = cost.reference(T)
    assert cost(T, {"psi": smooth}) == pytest.approx(0.0, abs=1e-9)
    j1 = cost(T, {"psi": psi1})
    half = smooth + 0.5 * (psi1 - smooth)
    assert cost(T, {"psi": half}) == pytest.approx(0.5 * j1, rel=1e-6)


def test_weighted_cost_normalises_each_term_by_iteration_one():
    a = np.sin(2 * np.pi * 2 * T)
    p = 100 + 50 * np.sin(2 * np.pi * 2 * T)
    spec = CostSpec("weighted", terms=[(0.7, CostSpec("integral_abs", "accelerometer")),
                                       (0.3, CostSpec("integral_abs", "p_raise", highpass_hz=0.5))])
    cost = Cost(spec, T, {"accelerometer": a, "p_raise": p})
    assert cost(T, {"accelerometer": a, "p_raise": p}) == pytest.approx(1.0)
    assert cost(T, {"accelerometer": 0.5 * a, "p_raise": p}) == pytest.approx(0.7 * 0.5 + 0.3, rel=1e-3)


def test_bad_specs_say_why():
    with pytest.raises(ValueError, match="must be one of"):
        CostSpec("rms")
    with pytest.raises(ValueError, match="needs terms"):
        CostSpec("weighted")
    with pytest.raises(ValueError, match="fewer than 10 samples"):
        integral_abs(T, T, 20.0, 30.0)


def test_travel_loss_is_the_fraction_of_the_motion_lost():
    psi1 = 100 + 15 * np.clip(T - 1.0, 0.0, None)          # 15 deg/s from t = 1 s
    cost = Cost(CostSpec("travel_loss", "psi", t1=1.0, t2=3.0), T, {"psi": psi1})
    assert cost(T, {"psi": psi1}) == 0.0
    slower = 100 + 12 * np.clip(T - 1.0, 0.0, None)
    assert cost(T, {"psi": slower}) == pytest.approx(0.2, rel=1e-3)
    tolerant = Cost(CostSpec("travel_loss", "psi", t1=1.0, t2=3.0, tolerance=0.05), T, {"psi": psi1})
    assert tolerant(T, {"psi": slower}) == pytest.approx(0.15, rel=1e-3)
    assert tolerant(T, {"psi": 100 + 14.5 * np.clip(T - 1.0, 0.0, None)}) == 0.0      # 3 % slower: free
    with pytest.raises(ValueError, match="does not move"):
        Cost(CostSpec("travel_loss", "psi"), T, {"psi": np.full_like(T, 100.0)})


def test_psi_is_an_alias_of_the_angle_target():
    spec = CostSpec("travel_loss", "psi", t1=1.0, t2=3.0)
    assert spec.target == "angle" and spec.targets() == {"angle"}
    psi1 = 100 + 15.0 * np.clip(T - 1.0, 0.0, None)
    # the signals may come under either name: older callers pass psi, the episodes give angle
    assert Cost(spec, T, {"angle": psi1})(T, {"angle": psi1}) == 0.0
    assert Cost(spec, T, {"psi": psi1})(T, {"psi": psi1}) == 0.0


def test_a_reference_fit_that_misses_its_ends_says_so():
    from hydrodamp_controller.performance import reference_fit
    t = np.linspace(0.0, 1.0, 500)
    # a step in the middle: no polynomial of order 3 or less meets both ends within 0.001
    y = np.where(t < 0.5, 0.0, 1.0) + 0.3 * np.sin(40 * t)
    ref = reference_fit(t, y, 0.0, 1.0, end_tol=1e-3, max_order=3)
    assert not ref.meets_ends and ref.order == 3
    assert "no polynomial up to order 3 meets the open loop" in ref.note
    smooth = reference_fit(t, 2.0 * t, 0.0, 1.0)
    assert smooth.meets_ends and smooth.order == 1 and smooth.note == ""


def test_creep_is_the_drift_over_a_window_beyond_the_open_loops_own():
    settle1 = 140.0 + 0.03 * np.clip(T - 4.0, 0.0, None) / 6.0      # the open loop drifts 0.03 deg in [4, 10] s
    cost = Cost(CostSpec("creep", "angle", t1=4.0, tolerance=0.05), T, {"angle": settle1})
    assert cost(T, {"angle": settle1}) == 0.0
    assert cost(T, {"angle": settle1 + 0.3}) == 0.0                   # elsewhere, but not moving: final_offset's job
    up = settle1 + 0.2 * np.clip(T - 4.0, 0.0, 2.0) / 2.0             # creeps 0.2 deg up after t1, then holds
    assert cost(T, {"angle": up}) == pytest.approx(0.15, abs=1e-3)
    assert cost(T, {"angle": settle1 - 0.06 * np.clip(T - 4.0, 0.0, None) / 6.0}) == pytest.approx(0.01, abs=1e-3)


def test_final_offset_judged_from_the_release_is_where_the_stop_left_the_boom():
    """Judged from y(t1) (a stop's release), against the open loop's end from its own release: a
    run released elsewhere (its travel before differs, as on a machine from run to run) that stops
    as the open loop does costs nothing; overshooting further costs what lies beyond the tolerance;
    stopping closer to the release, on the same side, costs nothing; sinking back past it costs."""
    t = np.linspace(0.0, 4.0, 2001)

    def stop(release, overshoot):
        return np.where(t < 1.0, 35.0 - 14.0 * t + (release - 21.0), release + overshoot * (1 - np.exp(-(t - 1.0) / 0.2)))
    spec = judged_from_t1(CostSpec("weighted", terms=[(5.0, CostSpec("final_offset", "angle", t1=1.0, tolerance=0.2))]))
    cost = Cost(spec.terms[0][1], t, {"angle": stop(21.0, -0.3)})
    assert cost(t, {"angle": stop(21.0, -0.3)}) == 0.0
    assert cost(t, {"angle": stop(22.0, -0.3)}) == pytest.approx(0.0, abs=1e-9)      # released 1 deg higher
    assert cost(t, {"angle": stop(22.0, -0.8)}) == pytest.approx(0.3, abs=1e-3)      # 0.5 further than the open loop
    assert cost(t, {"angle": stop(21.0, -0.05)}) == 0.0                              # closer to the release
    assert cost(t, {"angle": stop(21.0, +0.4)}) == pytest.approx(0.5, abs=1e-3)      # back past it: 0.7 - 0.2
    absolute = Cost(CostSpec("final_offset", "angle", t1=1.0, tolerance=0.2), t, {"angle": stop(21.0, -0.3)})
    assert absolute(t, {"angle": stop(22.0, -0.3)}) == pytest.approx(0.8, abs=1e-3)  # the plan's own: the end
