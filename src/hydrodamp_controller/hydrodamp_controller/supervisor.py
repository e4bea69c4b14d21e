"""Safety supervisor: what stands between the damping correction and the valve.

Per section, every sample:
- the correction is limited to the configured authority and slew rate, then combined with the
  operator command (added, or shaped through the valve's metering map: the limits then apply to the
  metered opening, :mod:`valve_command`), and the result is in [-1, 1];
- a fault on an input the section needs (stale, NaN, out of range, estimator invalid) drops the
  section to pass-through of the operator command in that same sample and keeps the reason;
- recovery is deliberate: the inputs must stay healthy for ``recovery_hold_s``, then the correction
  is ramped back in over ``recovery_ramp_s``;
- the slew rate has a floor (``SLEW_RATE_MIN``): a correction limited to a slew rate of zero would
  freeze where it was and keep the valve open with the lever at rest; and a cut of ``authority``
  acts in the same sample (the held correction is clamped to it, not slewed down to it).
(The node floors the recovery times too; the in-process simulations run them at zero. The
controller's hard limit on the current's step per sample: :mod:`controller`.)
(That a boom at rest with a zero command gets exactly zero current is the compensator's signal
dead band: see :mod:`compensator`.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum


class Mode(Enum):
    DAMPING = "damping"
    FALLBACK = "fallback"        # pass-through, an input is unhealthy
    RECOVERING = "recovering"    # inputs healthy again, correction ramping back in
    OPEN_LOOP = "open_loop"      # pass-through by choice (the node's mode parameter)


SLEW_RATE_MIN = 1.0     # 1/s: the correction can always return to zero within one second


@dataclass(kw_only=True)
class SupervisorConfig:
    authority: float = 0.3          # |correction| limit, normalised current
    slew_rate: float = 20.0         # correction change limit, 1/s
    recovery_hold_s: float = 0.5
    recovery_ramp_s: float = 0.5

    def __post_init__(self) -> None:
        for name, lo, hi in (("authority", 0.0, 1.0), ("slew_rate", SLEW_RATE_MIN, 1e6),
                             ("recovery_hold_s", 0.0, 60.0), ("recovery_ramp_s", 0.0, 60.0)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and lo <= v <= hi):
                raise ValueError(f"{name}: {v!r}: must lie in [{lo}, {hi}]")


def input_fault(name: str, value: float, age: float, timeout: float, lo: float, hi: float) -> str | None:
    """Why an input cannot be used (None if it can): never received or stale, NaN, out of range."""
    if age == math.inf:
        return f"{name}: no sample yet"
    if age > timeout:
        return f"{name}: stale ({age * 1e3:.0f} ms old, timeout {timeout * 1e3:.0f} ms)"
    if value != value:
        return f"{name}: NaN"
    if not lo <= value <= hi:
        return f"{name}: {value:.4g} out of range [{lo:.4g}, {hi:.4g}]"
    return None


def stamp_fault(name: str, stamp: float, now: float, last: float, timeout: float, skew: float) -> str | None:
    """Why a message's header stamp (s) makes it unusable at ``now`` (s, the same clock: the ROS
    clock, which is the sensors' clock on the machine and /clock in a simulation), None if it is
    usable: older than ``timeout`` (delivered late, or stamped by a clock far behind: 1970), more
    than ``skew`` ahead of ``now`` (a clock ahead, or a replayed future), or before the last sample's
    ``last`` (a clock that jumped back, a second source on the topic)."""
    if stamp > now + skew:
        return f"{name}: stamped {(stamp - now) * 1e3:.0f} ms in the future (skew bound {skew * 1e3:.0f} ms)"
    if now - stamp > timeout:
        return f"{name}: stamp {now - stamp:.3g} s old (timeout {timeout * 1e3:.0f} ms)"
    if stamp < last:
        return f"{name}: stamp jumped back {(last - stamp) * 1e3:.1f} ms"
    return None


class SectionSupervisor:
    def __init__(self, config: SupervisorConfig, dt: float):
        self.cfg, self.dt = config, dt
        self.mode = Mode.FALLBACK
        self.reason = "starting: waiting for healthy inputs"
        self.faults = 0               # transitions into fallback
        self._healthy_for = 0.0
        self._factor = 0.0            # share of the correction passed on (recovery ramp)
        self._u = 0.0                 # correction after authority and slew limits

    def step(self, command: float, correction: float, fault: str | None, open_loop: bool = False) -> float:
        """Operator command and raw correction -> valve current (the limited correction added to the
        command as a current, the sum in [-1, 1]). The controller shapes it through the valve's
        metering map instead: :meth:`limited`."""
        command = min(max(command, -1.0), 1.0) if command == command else 0.0
        u = self.limited(correction, fault, open_loop)
        return command if u is None else min(max(command + u, -1.0), 1.0)

    def limited(self, correction: float, fault: str | None, open_loop: bool = False) -> float | None:
        """The correction after the fault handling, recovery ramp, authority and slew limits; None
        when the section passes the operator command through (open loop, a fault, recovering)."""
        cfg = self.cfg
        if open_loop:
            self.mode, self.reason = Mode.OPEN_LOOP, "open loop (mode parameter)"
            self._drop()
            return None
        if fault is not None or correction != correction:
            if self.mode is not Mode.FALLBACK:
                self.faults += 1
            self.mode, self.reason = Mode.FALLBACK, fault or "correction is NaN"
            self._drop()
            return None
        if self.mode in (Mode.FALLBACK, Mode.OPEN_LOOP):
            self._healthy_for += self.dt
            if self._healthy_for < cfg.recovery_hold_s:
                return None
            self.mode, self.reason = Mode.RECOVERING, "inputs healthy: ramping the correction in"
        if self.mode is Mode.RECOVERING:
            ramp = cfg.recovery_ramp_s
            self._factor = 1.0 if ramp <= 0.0 else min(1.0, self._factor + self.dt / ramp)
            if self._factor >= 1.0:
                self.mode, self.reason = Mode.DAMPING, "damping"
        a = cfg.authority
        u = min(max(correction, -a), a)
        du = max(cfg.slew_rate, SLEW_RATE_MIN) * self.dt
        self._u = min(max(self._u + min(max(u - self._u, -du), du), -a), a)
        return self._factor * self._u

    @property
    def healthy(self) -> bool:
        return self.mode in (Mode.DAMPING, Mode.RECOVERING)

    def _drop(self) -> None:
        self._healthy_for = 0.0
        self._factor = 0.0
        self._u = 0.0
