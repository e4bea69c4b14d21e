"""The live tuner's statistics: whether re-runs of the result cost less than the start's."""
from __future__ import annotations

import math

import numpy as np

CONFIRM_P = 0.1     # the result is written if a lower mean cost than the start's is this unlikely by chance


def mean_std(values: list[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (0 for a single value)."""
    return float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else 0.0


def confirmed_better(start: list[float], result: list[float]) -> tuple[bool, float]:
    """Whether the result's re-runs cost less than the start's beyond their spread: Welch's
    one-sided t-test (scipy.stats.ttest_ind, unequal variances) at CONFIRM_P; (better, p).

    Welch's test, not "the means apart by more than both standard deviations": a start on a cliff
    edge (the excavator's stop at gains that sink the boom with a sample more latency) scores 0.14
    in one episode and 0.6 in the next, and that spread of its own kept it against a result at
    0.131 +/- 0.001. With one run each there is no spread: a lower cost is taken as it is."""
    from scipy.stats import ttest_ind
    if min(len(start), len(result)) < 2:
        return float(np.mean(result)) < float(np.mean(start)), math.nan
    p = float(ttest_ind(result, start, equal_var=False, alternative="less").pvalue)
    if math.isnan(p):                        # both without spread
        return float(np.mean(result)) < float(np.mean(start)), math.nan
    return p < CONFIRM_P, p
