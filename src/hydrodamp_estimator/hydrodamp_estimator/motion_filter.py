"""Velocity and acceleration of the estimated stroke (seed 7.5.3): Butterworth low-pass, then differences.

The low-pass is designed by scipy (``butter(..., output='sos')``) and run here as a per-sample biquad
cascade (transposed direct form II, compiled with numba): scipy's ``sosfilt`` called for one sample
costs tens of microseconds, the compiled recursion about one, and the estimator has 50 us per step. The differences are
backward (velocity: one sample, acceleration: second difference), adding half a sample and one
sample of delay. :meth:`MotionFilter.phase_lag_deg` reports the whole lag at a frequency, which the
seed observed as the estimate lagging the accelerometer (Fig. 64-65).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from scipy.signal import butter, group_delay, sos2tf, sosfreqz


@njit(cache=True)
def cascade_step(sos, z, hist, x, dt, out):
    """One sample through the biquads (transposed direct form II), then the backward differences;
    ``out`` rows get [filtered, rate, acceleration] per channel."""
    for c in range(x.shape[0]):
        u = x[c]
        for i in range(sos.shape[0]):
            y = sos[i, 0] * u + z[i, c, 0]
            z[i, c, 0] = sos[i, 1] * u - sos[i, 4] * y + z[i, c, 1]
            z[i, c, 1] = sos[i, 2] * u - sos[i, 5] * y
            u = y
        hist[2, c], hist[1, c], hist[0, c] = hist[1, c], hist[0, c], u
        out[0, c] = u
        out[1, c] = (hist[0, c] - hist[1, c]) / dt
        out[2, c] = (hist[0, c] - 2.0 * hist[1, c] + hist[2, c]) / (dt * dt)


class MotionFilter:
    """x -> (x_f, v, a) per sample for ``n`` channels at sample time ``dt``."""

    def __init__(self, cutoff_hz: float, dt: float, order: int = 2, n: int = 1):
        if not 0 < cutoff_hz < 0.5 / dt:
            raise ValueError(f"cutoff_hz: {cutoff_hz}: must lie between 0 and the Nyquist frequency {0.5 / dt:g} Hz")
        self.sos = butter(order, cutoff_hz, btype="low", output="sos", fs=1.0 / dt)
        self.dt, self.n = dt, n
        self.z = np.zeros((len(self.sos), n, 2))
        self.hist = np.zeros((3, n))
        self.primed = False

    def reset(self, x0: np.ndarray | float | None = None) -> None:
        """Start at rest at x0 (the filter's steady state for a constant input)."""
        self.z[:] = 0.0
        self.primed = False
        if x0 is not None:
            self._prime(np.broadcast_to(np.asarray(x0, float), (self.n,)))

    def _prime(self, x: np.ndarray) -> None:
        # steady state of each section for a constant input: z = solve for fixed point
        u = x.copy()
        for i, (b0, b1, b2, a0, a1, a2) in enumerate(self.sos):
            gain = (b0 + b1 + b2) / (1 + a1 + a2)
            y = gain * u
            self.z[i, :, 1] = b2 * u - a2 * y
            self.z[i, :, 0] = b1 * u - a1 * y + self.z[i, :, 1]
            u = y
        self.hist[:] = x
        self.primed = True

    def step(self, x: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if isinstance(x, np.ndarray) and x.shape == (self.n,) and x.dtype == np.float64:
            x = x.copy()        # the common case, without broadcast_to's overhead (~10 us)
        else:
            x = np.broadcast_to(np.asarray(x, float), (self.n,)).copy()
        if not self.primed:
            self._prime(x)
        out = np.empty((3, self.n))
        cascade_step(self.sos, self.z, self.hist, x, self.dt, out)
        return out[0], out[1], out[2]

    def phase_lag_deg(self, f_hz: float) -> float:
        """Lag of the acceleration estimate behind the true acceleration at f (filter + differences)."""
        _, h = sosfreqz(self.sos, worN=[f_hz], fs=1.0 / self.dt)
        filt = -np.degrees(np.unwrap([np.angle(h[0])])[0])
        return float(filt + 360.0 * f_hz * self.dt)   # second backward difference: one sample

    def rate_delay_samples(self, f_hz: float) -> float:
        """Group delay of the rate estimate at f in samples: the filter's, plus half a sample for the
        backward difference (9.9 + 0.5 at 3 Hz for the 12 Hz, 2nd-order filter at 500 Hz)."""
        _, gd = group_delay(sos2tf(self.sos), w=[f_hz], fs=1.0 / self.dt)
        return float(gd[0]) + 0.5
