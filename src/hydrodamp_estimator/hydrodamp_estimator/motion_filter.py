"""Velocity and acceleration of the estimated stroke (seed 7.5.3): Butterworth low-pass, then differences.

The low-pass is designed by scipy (``butter(..., output='sos')``) and run here as a per-sample biquad
cascade (transposed direct form II): scipy's ``sosfilt`` called for one sample costs tens of
microseconds, the recursion a few, and the estimator has 50 us per step. The differences are
backward (velocity: one sample, acceleration: second difference), adding half a sample and one
sample of delay. :meth:`MotionFilter.phase_lag_deg` reports the whole lag at a frequency, which the
seed observed as the estimate lagging the accelerometer (Fig. 64-65).
"""
from __future__ import annotations

import numpy as np
from scipy.signal import butter, sosfreqz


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
        x = np.broadcast_to(np.asarray(x, float), (self.n,)).copy()
        if not self.primed:
            self._prime(x)
        u = x
        for i, (b0, b1, b2, _, a1, a2) in enumerate(self.sos):
            z = self.z[i]
            y = b0 * u + z[:, 0]
            z[:, 0] = b1 * u - a1 * y + z[:, 1]
            z[:, 1] = b2 * u - a2 * y
            u = y
        h = self.hist
        h[2], h[1], h[0] = h[1], h[0], u
        v = (h[0] - h[1]) / self.dt
        a = (h[0] - 2 * h[1] + h[2]) / self.dt ** 2
        return u.copy(), v, a

    def phase_lag_deg(self, f_hz: float) -> float:
        """Lag of the acceleration estimate behind the true acceleration at f (filter + differences)."""
        _, h = sosfreqz(self.sos, worN=[f_hz], fs=1.0 / self.dt)
        filt = -np.degrees(np.unwrap([np.angle(h[0])])[0])
        return float(filt + 360.0 * f_hz * self.dt)   # second backward difference: one sample
