"""The supervisor's watch on the boom at rest: a correction that moves the boom off is withdrawn.

With the lever at zero every correction jumps the valve's overlap, so the loop at rest is a relay;
on a valve whose lowering flow under load exceeds its raising flow (an open centre that must first
close before the pump reaches the load, a larger meter-out edge, an overlap other than the
description's) a correction that looks symmetric in current moves oil down, and a boom damped
after a stop sinks while a high-passed accelerometer sees nothing. No model of the valve can rule
that out on a machine it does not describe exactly, so the watch measures the boom itself - the
joint angle of the machine's angle sensor where it has one, else the estimator's (H9, from the
workport pressures and the current, integrated through the same description's valve model) - per
section:

- **hold**: once the boom is more than ``hold_deg`` from the angle at which the lever returned to
  zero, a demand that would move it further out is cut (:meth:`RestWatch.hold`);

- **travel**: from the angle at which the lever returned to zero, |theta - theta_release| may not
  exceed ``travel_deg`` (the stop's own travel: the shipped machines' open loops go 0.4-1.3 deg past
  the release while the valve closes and the oil springs ring out);
- **creep**: the angle low-passed at ``CREEP_LOWPASS_HZ`` from the release on (the ringing's mean,
  not a sample of it) may not leave the value it had ``settle_s`` after the release, when the
  ringing has decayed, by more than ``creep_deg`` (the open loop of a machine without counterbalance
  valves holds within a few hundredths of a degree; its drift is the leakage across the closed spool);
- **one way**: from ``settle_s``, the correction may not keep metering one way: once it has demanded
  ``ONE_WAY_MIN`` (share of the full opening x s) the net of its demands may not exceed
  ``ONE_WAY_SHARE`` of their sum (a damping correction swings about zero).

Beyond travel, creep or one way the correction is withdrawn, ramped to zero over ``withdraw_s`` (a correction cut
in one sample would itself kick the boom), and stays withdrawn until the lever moves again; the
reason goes to /diagnostics. Without a usable angle (no estimator, a stale or NaN one) the watch is
blind, and a correction at rest lasts at most until ``settle_s`` after the release: the stop's
ringing is damped, nothing after it can move the boom unseen.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

CREEP_LOWPASS_HZ = 1.0      # passes a creep, takes the oil springs' 3-8 Hz ringing and the sensor's noise out
ONE_WAY_MIN = 0.3           # share x s: two periods of a 1 Hz ringing at the shipped 0.3 authority
ONE_WAY_SHARE = 0.6

# the bounds' floors and ceilings: below the floors the sensor's noise (0.05 deg, low-passed) and the
# stop's own travel would trip every damped stop; above the ceilings the watch would let a boom sink
# further than any operator accepts
LIMITS = {"travel_deg": (0.3, 5.0), "creep_deg": (0.02, 1.0), "settle_s": (0.3, 5.0), "withdraw_s": (0.0, 2.0),
          "hold_deg": (0.05, 5.0)}
SENSE_MIN_DEG = 0.2         # a motion this long tells which way the angle goes for a raise


@dataclass(frozen=True, kw_only=True)
class RestWatchConfig:
    travel_deg: float = 3.0     # from the release angle, while the stop rings out
    creep_deg: float = 0.1      # from the angle at settle_s after the release, low-passed
    settle_s: float = 1.0       # after the release: the ringing has decayed
    withdraw_s: float = 0.2     # ramp of the withdrawal
    one_way: bool = True        # a correction that keeps metering one way is withdrawn
    hold_deg: float = 0.3       # beyond this from the release, the correction may only bring the boom back

    def __post_init__(self) -> None:
        for name, (lo, hi) in LIMITS.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
                raise ValueError(f"rest_watch.{name}: {v!r}: must lie in [{lo}, {hi}]")


class RestWatch:
    """One section's watch. :meth:`step` each sample gives the share of the correction to pass on."""

    def __init__(self, cfg: RestWatchConfig, dt: float):
        self.cfg, self.dt = cfg, dt
        self._a = math.exp(-2.0 * math.pi * CREEP_LOWPASS_HZ * dt)
        self.reason: str | None = None      # why the correction is withdrawn (None: it is not)
        self._start, self._lever = math.nan, 0.0     # the motion's start angle and lever sign
        self.sense = 0.0                    # +1: the angle rises with a raising current, -1 falls, 0 unknown
        self._rearm()

    def hold(self, demand: float) -> float:
        """The demand at rest, held to the release position (the seed's boom angle compensator,
        Fig. 80, as a bound rather than a second loop): once the boom is more than ``hold_deg`` from
        where the lever returned to zero, a demand that would move it further out is cut to zero
        (one that brings it back passes). The pressure feedback keeps damping inside the band and on
        the way back; it can no longer carry the boom away (on the second plant's sinker, held at 0.3
        deg every stop ended within 0.5 deg of the open loop's from the release, at 0.5 deg five of
        twelve did not: bench/rest_hold.py). A PI towards the
        release angle instead, the loader's compensator, is a relay at rest: every correction jumps
        the overlap, and on that valve it kept metering and moved the boom 0.2-0.6 deg."""
        if self.sense == 0.0 or self._angle != self._angle or self._release != self._release:
            return demand
        out = self.sense * math.degrees(self._angle - self._release)      # > 0: beyond it, on the raise side
        if out > self.cfg.hold_deg and demand > 0.0:
            return 0.0
        if out < -self.cfg.hold_deg and demand < 0.0:
            return 0.0
        return demand

    def _rearm(self) -> None:
        self.reason = None
        self._factor = 1.0
        self._t = 0.0                        # since the release
        self._release = math.nan
        self._settled = math.nan
        self._lp = math.nan
        self._net = self._gross = 0.0
        self._angle = math.nan               # the last trusted angle

    @property
    def withdrawn(self) -> bool:
        return self.reason is not None

    def step(self, lever: float, angle: float | None, demand: float = 0.0) -> float:
        """The share in [0, 1] of the correction passed on this sample; ``angle`` (rad) None or NaN
        when there is none to trust (no sample, stale, NaN); ``demand``: the correction's opening
        demand this sample, before the share (0 while it passes the lever through)."""
        blind = angle is None or angle != angle
        if lever != 0.0:
            if self._lever == 0.0 or (lever > 0.0) != (self._lever > 0.0):
                self._start = math.nan if blind else angle
            self._lever = lever
            if not blind:
                self._angle = angle
            self._rearm()
            return 1.0
        if self._lever != 0.0:          # the release: which way did the motion move the angle?
            moved = math.degrees(angle - self._start) if not blind and self._start == self._start else 0.0
            self.sense = math.copysign(1.0, moved * self._lever) if abs(moved) >= SENSE_MIN_DEG else self.sense
            self._lever = 0.0
        cfg = self.cfg
        self._t += self.dt
        if not blind:
            self._angle = angle
        if self.reason is None:
            if blind:
                if self._t >= cfg.settle_s:
                    self.reason = "no joint angle to watch the boom at rest: correction withdrawn after the stop"
            else:
                self.reason = self._check(angle)
        if self.reason is None and cfg.one_way and self._t >= cfg.settle_s:
            self._net += demand * self.dt
            self._gross += abs(demand) * self.dt
            if self._gross >= ONE_WAY_MIN and abs(self._net) > ONE_WAY_SHARE * self._gross:
                way = "raising" if self._net > 0.0 else "lowering"
                self.reason = (f"correction kept {way} at rest ({abs(self._net) / self._gross:.0%} of its demand one "
                               f"way): withdrawn until the lever moves")
        if self.reason is not None:
            ramp = cfg.withdraw_s
            self._factor = 0.0 if ramp <= 0.0 else max(0.0, self._factor - self.dt / ramp)
        return self._factor

    def _check(self, angle: float) -> str | None:
        cfg = self.cfg
        if math.isnan(self._release):
            self._release = self._lp = angle
        self._lp = self._a * self._lp + (1.0 - self._a) * angle
        travel = math.degrees(angle - self._release)
        if abs(travel) > cfg.travel_deg:
            return (f"boom moved {travel:+.2f} deg from where the lever returned to zero (bound "
                    f"{cfg.travel_deg:g} deg): correction withdrawn until the lever moves")
        if self._t < cfg.settle_s:
            return None
        if math.isnan(self._settled):
            self._settled = self._lp
            return None
        creep = math.degrees(self._lp - self._settled)
        if abs(creep) > cfg.creep_deg:
            return (f"boom crept {creep:+.2f} deg at rest since the stop settled (bound {cfg.creep_deg:g} "
                    f"deg): correction withdrawn until the lever moves")
        return None
