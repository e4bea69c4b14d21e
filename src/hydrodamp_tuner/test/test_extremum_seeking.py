"""Extremum seeking of seed Fig. 29 on static maps with a known optimum."""
import math

import numpy as np
import pytest

from hydrodamp_tuner.extremum_seeking import ESConfig, ExtremumSeeker, GainBounds

BOUNDS = [GainBounds("P", -1.0, 1.0), GainBounds("D", -0.01, 0.01)]


def seek(cost, bounds=BOUNDS, iterations=150, noise=0.0, config=None, seed=0):
    rng = np.random.default_rng(seed)
    es = ExtremumSeeker(bounds, config)
    ran = []
    for _ in range(iterations):
        g = es.gains()
        ran.append(g)
        es.update(cost(g) + noise * rng.standard_normal())
    return es, np.array(ran)


def test_quadratic_reaches_its_minimum():
    opt = np.array([0.4, -0.004])
    es, _ = seek(lambda g: 1.0 + 2.0 * (g[0] - opt[0]) ** 2 + ((g[1] - opt[1]) / 0.01) ** 2)
    est = es.estimate()
    assert abs(est[0] - opt[0]) < 0.02
    assert abs(est[1] - opt[1]) < 0.0005


def test_skewed_valley():
    # a narrow valley along the diagonal of the normalised box (P and D trade off), curvatures 17:1
    def cost(g):
        a, b = g[0] - 0.3, (g[1] - 0.002) / 0.01
        return 1.0 + 5.0 * (a - b) ** 2 + 0.3 * (a + b) ** 2
    es, _ = seek(cost, iterations=150)
    assert cost(es.estimate()) < 1.01


def test_noisy_map():
    opt = np.array([0.4, -0.004])
    cost = lambda g: 1.0 + 2.0 * (g[0] - opt[0]) ** 2 + ((g[1] - opt[1]) / 0.01) ** 2  # noqa: E731
    es, _ = seek(cost, noise=0.02)                           # 2 % of the cost, every iteration
    assert cost(es.estimate()) < 1.01


def test_perturbed_gains_never_leave_the_bounds():
    # the optimum lies outside the box: the search presses against the bound but never crosses it
    es, ran = seek(lambda g: (g[0] - 5.0) ** 2 + ((g[1] + 0.05) / 0.01) ** 2)
    assert np.all(ran[:, 0] <= 1.0) and np.all(ran[:, 0] >= -1.0)
    assert np.all(ran[:, 1] <= 0.01) and np.all(ran[:, 1] >= -0.01)
    assert es.estimate()[0] > 0.9 and es.estimate()[1] < -0.009


def test_starts_from_zero_gains_and_dithers_each_gain_at_its_own_frequency():
    es, ran = seek(lambda g: 1.0, iterations=64, config=ESConfig(alpha_decay=1.0))
    assert np.allclose(es.estimate(), 0.0)            # a flat map: the estimate stays at the start
    spectra = [np.abs(np.fft.rfft(ran[:, i] - ran[:, i].mean())) for i in range(2)]
    peaks = [int(np.argmax(s)) for s in spectra]
    assert peaks[0] != peaks[1]
    assert math.isclose(ran[0, 0], 0.35, rel_tol=1e-9)  # k = 0: theta^ + alpha cos(0), normalised over [-1, 1]


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="distinct"):
        ExtremumSeeker(BOUNDS, ESConfig(omegas=(1.0, 1.0)))
    with pytest.raises(ValueError, match="unit circle"):
        ESConfig(phi=-1.2)
    with pytest.raises(ValueError, match="lower bound"):
        GainBounds("P", 1.0, -1.0)
    with pytest.raises(ValueError, match="not finite"):
        ExtremumSeeker(BOUNDS).update(float("nan"))


def test_scaled_normalisation_maps_the_bounds_and_zero_and_resolves_small_gains():
    lin, fine = GainBounds("P", -0.2, 0.2), GainBounds("P", -0.2, 0.2, scale=0.01)
    for b in (lin, fine):
        assert b.normalise(-0.2) == pytest.approx(-1.0) and b.normalise(0.2) == pytest.approx(1.0)
        assert b.normalise(0.0) == pytest.approx(0.0)
        for g in (-0.15, -0.006, 0.0004, 0.07):
            assert b.denormalise(b.normalise(g)) == pytest.approx(g, abs=1e-12)
    # one normalised step of 0.05 from zero: 1 % of the range linearly, 1.9e-3 with the scale ...
    assert lin.denormalise(0.05) == pytest.approx(0.01)
    assert fine.denormalise(0.05) == pytest.approx(0.01 * math.sinh(0.05 * math.asinh(20.0)))
    # ... and near the bound a step moves the scaled gain by a fixed fraction of itself
    assert fine.denormalise(1.0) / fine.denormalise(0.95) == pytest.approx(math.exp(0.05 * math.asinh(20.0)), rel=2e-3)
    asym = GainBounds("D", -0.001, 0.004, scale=0.0005)
    assert asym.normalise(-0.001) == pytest.approx(-1.0) and asym.normalise(0.004) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="scale"):
        GainBounds("P", -1.0, 1.0, scale=0.0)


def test_a_narrow_optimum_near_zero_is_found_with_a_scale_and_missed_without():
    # the crane's part-lever points: the best gain is 3 % of the bound, the dip 2 % of the range wide
    def cost(g):
        return 1.0 - 0.6 * math.exp(-((g[0] + 0.006) / 0.004) ** 2)
    lin, _ = seek(cost, bounds=[GainBounds("P", -0.2, 0.2)])
    fine, _ = seek(cost, bounds=[GainBounds("P", -0.2, 0.2, scale=0.01)])
    assert cost(lin.estimate()) > 0.8                  # the wide dither jumps over the dip
    assert cost(fine.estimate()) < 0.45                # the fine search sits in it
    assert abs(fine.estimate()[0] + 0.006) < 0.002


@pytest.mark.parametrize("n", [3, 4])
@pytest.mark.parametrize("phi", [-0.6, -0.3, 0.0, 0.3])
def test_the_mean_update_of_every_gain_is_its_gradient(n, phi):
    """On a static quadratic map and a fixed estimate, the demodulated cost of each gain averages to
    alpha beta |H(w_i)| dJ/du_i / 2 (Fig. 29: J = J0 + g alpha cos(w k) high-passed is |H| g alpha
    cos(w k + arg H); demodulated in phase, its mean is that). The estimate is held by a tiny gamma
    and the dither by alpha_decay = 1, so the average is of the update the seeker would make there."""
    grad = np.array([0.8, -0.5, 0.3, -0.6])[:n]
    curv = np.array([0.4, 0.7, 0.2, 0.5])[:n]
    bounds = [GainBounds(f"g{i}", -1.0, 1.0) for i in range(n)]
    gamma, alpha = 1e-9, 0.05
    cfg = ESConfig(alpha=alpha, alpha_min=alpha, alpha_decay=1.0, gamma=gamma, phi=phi, max_step=math.inf)
    es = ExtremumSeeker(bounds, cfg)
    steps = []
    for _ in range(6000):
        u = es.normalised()
        before = es.state.theta_hat.copy()
        es.update(1.0 + grad @ u + 0.5 * curv @ u ** 2)
        steps.append(es.state.theta_hat - before)
    mean_xi = -np.mean(steps[200:], axis=0) / gamma           # the filter's start transient left out
    z = np.exp(1j * es.omegas)
    h = np.abs((z - 1.0) / (z + phi))
    expected = alpha * cfg.beta * h * grad / 2.0
    # 6000 iterations: the beating of near-commensurate dither pairs (0.37 + 0.53 against 0.89 pi)
    # leaves a few per cent of the mean; a wrong demodulation phase is off by 13-80 % or flips the sign
    assert np.all(np.sign(mean_xi) == np.sign(expected)), (mean_xi, expected)
    assert np.allclose(mean_xi, expected, rtol=0.05), (mean_xi / expected)
