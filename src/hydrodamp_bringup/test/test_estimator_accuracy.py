"""accuracy.linear_bound / surrogate_floor: the information bound beside the estimator's
tip-acceleration correlation."""
import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from hydrodamp_bringup.estimator_accuracy import linear_bound, surrogate_floor

RNG = np.random.default_rng(7)
N, START = 1400, 150
SOS = butter(2, [1.0, 10.0], btype="band", fs=500.0, output="sos")


def inputs(channels=4):
    return sosfilt(SOS, RNG.standard_normal((N, channels)), axis=0)


def test_a_target_made_by_a_causal_filter_of_the_inputs_is_found():
    x = inputs()
    # seen through two channels, 10 and 40 ms late, plus 10 % noise
    y = np.zeros(N)
    y[40:] = 2.0 * x[35:-5, 1] - 0.7 * x[20:-20, 3]
    y += 0.1 * y.std() * RNG.standard_normal(N)
    r, floor = linear_bound(x, y, START, N), surrogate_floor(x, y, START, N)
    assert r > 0.95 and floor < 0.7


def test_a_target_the_inputs_do_not_carry_stays_at_the_floor():
    x = inputs()
    y = sosfilt(SOS, RNG.standard_normal(N))           # the same band, unrelated to x
    r, floor = linear_bound(x, y, START, N), surrogate_floor(x, y, START, N)
    assert 0.2 < floor < 0.7                            # the fit's freedom on a 1-10 Hz target
    assert abs(r - floor) < 0.15


def test_the_window_needs_the_filters_history():
    with pytest.raises(ValueError, match="history"):
        linear_bound(inputs(), np.zeros(N), 10, N)
