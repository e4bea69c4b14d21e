"""ISO 2631-1 W_k: the analog filter from the standard's parameters against its Table 3, the discrete
one within the bilinear transform's warping, and a_w of a sine."""
import math

import numpy as np
import pytest
from scipy import signal

from hydrodamp_tuner.iso2631 import WK_TABLE, weighted_rms, wk_analog, wk_filter


def test_the_analog_weighting_is_the_standards_table():
    b, a = wk_analog()
    f = np.array(sorted(WK_TABLE))
    _, h = signal.freqs(b, a, 2 * np.pi * f)
    for fi, hi in zip(f, np.abs(h)):
        assert hi == pytest.approx(WK_TABLE[fi], rel=0.005), fi


def test_the_discrete_causal_filter_at_500_hz():
    f = np.array(sorted(WK_TABLE))
    _, h = signal.sosfreqz(wk_filter(500.0), worN=f, fs=500.0)
    for fi, hi in zip(f, np.abs(h)):
        assert hi == pytest.approx(WK_TABLE[fi], rel=0.03 if fi <= 40 else 0.1), fi


def test_weighted_rms_of_a_sine_is_its_rms_times_the_weighting():
    t = np.arange(0, 30, 0.002)
    a = 2.0 * np.sin(2 * math.pi * 5.0 * t)
    assert weighted_rms(t, a, 5.0) == pytest.approx(2.0 / math.sqrt(2) * WK_TABLE[5.0], rel=0.01)
