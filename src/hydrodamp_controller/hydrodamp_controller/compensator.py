"""The damping compensator of seed 4.3 (Fig. 23-27): high-pass filter, then H10.

    y_U = s / (s + w_HP) y                 (4.14: the undesired, oscillating part of the feedback)
    u   = H10 y_U = (P* + I*/s + D* s) y_U  (4.15)

Optionally the feedback first passes a second-order Butterworth low-pass (``lowpass_hz``, designed
digitally by scipy's ``butter``: bilinear with the cut-off prewarped), an addition to the seed for
machines whose own hydraulic mode lies well above the vibration to damp: on the wheel loader the
boom's oil-spring mode (about 13 Hz) answers the valve six times more strongly than the 1.5-3 Hz
ride modes do, so any gain that acts on the ride drives that mode unstable unless the loop's gain up
there is cut.

The high-pass removes the steady part, so u oscillates about zero and does not move where the boom
ends up. I* needs the high-pass a second time, after its integral: the integral of the high-passed
signal is I* y / (s + w_HP), a low-pass of y itself with a DC gain of I*/w_HP, so a slow drift or a
held sample (an input stall) would drive the boom off with it. Realised as HP(I*/s HP(y)) =
I* s / (s + w_HP)^2 y: a band-pass, zero at DC like the P* and D* paths (the cab accelerometer's
I*, the cab's vertical velocity, is the one the wheel loader uses). D* s is realised with a first-order
roll-off, D* s / (tau_D s + 1), because the feedback is a sampled, noisy pressure (roll-off
``DERIVATIVE_ROLL_OFF_HZ``, above the booms' modes). All the filters are designed in continuous time
and discretised by scipy (``cont2discrete``, bilinear), so the compensator behaves the same at any
sample rate; the per-sample recursion is hand-written because scipy's ``lfilter`` costs ~20 us per
one-sample call and the controller has 30 us per step.

A boom at rest with a zero operator command must get exactly zero current (it must not creep on
sensor noise, which D* amplifies): the high-passed signal passes a soft dead band ``deadband``
(signal units; 5 sigma of the sensor noise by default, see controller.FEEDBACK_DEADBAND), so what is
left of noise alone is exactly zero and only a real oscillation gets a correction.

Gains change bumplessly: the integral is of I* y_U (a new I* only changes what is added from now),
and P*, D* move to a new value linearly over ``gain_ramp_s`` instead of jumping.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, cont2discrete

# Above the booms' modes (1-5 Hz on the crane), below the pressure noise: the derivative's roll-off.
DERIVATIVE_ROLL_OFF_HZ = 25.0


@dataclass
class Gains:
    """H10 gains (4.15) in valve current per unit of the feedback signal (see DampingController)."""
    p: float = 0.0
    i: float = 0.0
    d: float = 0.0

    def as_array(self) -> np.ndarray:
        return np.array([self.p, self.i, self.d], float)


def first_order(num: list[float], den: list[float], dt: float) -> tuple[float, float, float]:
    """Bilinear discretisation of (n1 s + n0) / (d1 s + d0): y_k = b0 u_k + b1 u_{k-1} - a1 y_{k-1}."""
    b, a, _ = cont2discrete((num, den), dt, method="bilinear")
    b = np.ravel(b) / a[0]
    a = np.ravel(a) / a[0]
    return float(b[0]), float(b[1]), float(a[1])


class H10Compensator:
    """High-pass + P* + HP(I*/s) + D* s / (tau_D s + 1) for one section, one sample at a time."""

    def __init__(self, dt: float, hp_cutoff_hz: float, derivative_roll_off_hz: float = DERIVATIVE_ROLL_OFF_HZ,
                 gain_ramp_s: float = 0.2, deadband: float = 0.0, lowpass_hz: float | None = None):
        if not 0.0 < hp_cutoff_hz < 0.5 / dt:
            raise ValueError(f"hp_cutoff_hz: {hp_cutoff_hz}: must lie between 0 and {0.5 / dt:g} Hz")
        if lowpass_hz is not None and not hp_cutoff_hz < lowpass_hz < 0.5 / dt:
            raise ValueError(f"lp_cutoff_hz: {lowpass_hz}: must lie between the high-pass ({hp_cutoff_hz:g} Hz) "
                             f"and {0.5 / dt:g} Hz")
        # one biquad, [b0, b1, b2, a1, a2] (a0 = 1), run in transposed direct form II
        self.lowpass = None if lowpass_hz is None else tuple(float(c) for c in
                                                             butter(2, lowpass_hz, fs=1.0 / dt, output="sos")[0, [0, 1, 2, 4, 5]])
        f_d = min(derivative_roll_off_hz, 0.45 / dt)
        w_hp, tau_d = 2 * np.pi * hp_cutoff_hz, 1.0 / (2 * np.pi * f_d)
        self.dt = dt
        self.deadband = deadband
        self.hp = first_order([1.0, 0.0], [1.0, w_hp], dt)           # 4.14
        self.der = first_order([1.0, 0.0], [tau_d, 1.0], dt)         # s / (tau_D s + 1)
        self.ramp_steps = max(1, int(round(gain_ramp_s / dt)))
        # plain floats, not arrays: the gains are touched every sample, and numpy's per-call cost on
        # three numbers was most of the controller's step
        self._g = [0.0, 0.0, 0.0]          # in use now
        self._target = (0.0, 0.0, 0.0)
        self._ramp = None                  # per-sample increments while ramping to the target
        self._ramp_left = 0
        self.reset()

    @property
    def gains(self) -> tuple[float, float, float]:
        """(P*, I*, D*) in use now."""
        return (self._g[0], self._g[1], self._g[2])

    def reset(self) -> None:
        """Filters to rest (the supervisor calls this when a section drops to pass-through)."""
        self._y_prev = self._hp_prev = self._e_prev = self._der_prev = 0.0
        self._lp1 = self._lp2 = 0.0
        self._integral = self._integral_hp = 0.0
        self._primed = False
        self.high_passed = 0.0          # y_U of the last sample (4.14), signal units

    def set_gains(self, gains, immediately: bool = False) -> None:
        """New target gains (Gains, an array or a tuple [P*, I*, D*]): at once, or ramped linearly over
        ``gain_ramp_s`` (P*, D*; the integral takes a new I* from now on, bumpless by construction)."""
        g = gains.as_array() if isinstance(gains, Gains) else gains
        target = (float(g[0]), float(g[1]), float(g[2]))
        if immediately:
            self._g = list(target)
            self._target = target
            self._ramp, self._ramp_left = None, 0
        elif target != self._target:
            self._target = target
            n = self.ramp_steps
            self._ramp = tuple((t - c) / n for t, c in zip(target, self._g))
            self._ramp_left = n

    def step(self, y: float) -> float:
        """Feedback sample y (signal units) -> damping correction u (current)."""
        lp = self.lowpass
        if not self._primed:            # start at rest on the first sample: no step through the filters
            if lp is not None:          # the low-pass's states at its steady state for y (DC gain 1)
                self._lp1 = y - lp[0] * y
                self._lp2 = lp[2] * y - lp[4] * y
            self._y_prev, self._primed = y, True
        if lp is not None:
            y_lp = lp[0] * y + self._lp1
            self._lp1 = lp[1] * y - lp[3] * y_lp + self._lp2
            self._lp2 = lp[2] * y - lp[4] * y_lp
            y = y_lp
        b0, b1, a1 = self.hp
        y_u = b0 * y + b1 * self._y_prev - a1 * self._hp_prev
        self._y_prev, self._hp_prev = y, y_u
        self.high_passed = y_u
        if y_u > self.deadband:
            e = y_u - self.deadband
        elif y_u < -self.deadband:
            e = y_u + self.deadband
        else:
            e = 0.0
        c0, c1, c2 = self.der
        de = c0 * e + c1 * self._e_prev - c2 * self._der_prev
        self._e_prev, self._der_prev = e, de
        g = self._g
        if self._ramp_left:
            self._ramp_left -= 1
            if self._ramp_left == 0:
                g[0], g[1], g[2] = self._target
                self._ramp = None
            else:
                r = self._ramp
                g[0] += r[0]
                g[1] += r[1]
                g[2] += r[2]
        integral = self._integral + g[1] * e * self.dt
        i_u = b0 * integral + b1 * self._integral - a1 * self._integral_hp
        self._integral, self._integral_hp = integral, i_u
        return g[0] * e + i_u + g[2] * de
