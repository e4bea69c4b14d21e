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
