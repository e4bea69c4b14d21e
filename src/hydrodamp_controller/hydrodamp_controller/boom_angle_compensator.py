"""Boom angle compensator of seed Fig. 80 (10.1): holds the carry angle while the machine drives.

On the wheel loader the damping compensator moves the boom to dissipate the road's energy; the
valve's leakage-free post-compensated section would then let the boom wander. The boom angle
compensator is a PI on the angle error e = beta_target - beta_rel, active while the operator's
lever is at zero; the target is the angle at which the lever returned to zero (the operator's
choice of carry position), re-latched at every release and kept through an input fault (the
supervisor passes the lever through meanwhile). Its output is limited, and its integrator frozen
while the output is at the limit (anti-windup) and reset whenever the lever moves.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class AngleHoldConfig:
    kp: float          # normalised current per rad of error
    ki: float          # per rad s
    limit: float       # largest |output|, normalised current


class BoomAngleCompensator:
    def __init__(self, cfg: AngleHoldConfig, dt: float):
        self.cfg, self.dt = cfg, dt
        self.reset()

    def reset(self) -> None:
        self.target = math.nan
        self.integral = 0.0

    def step(self, lever: float, angle: float) -> float:
        """Correction to add to the valve current this sample (0 while the lever moves)."""
        if lever != 0.0:
            self.reset()
            return 0.0
        if math.isnan(self.target):
            self.target = angle
        e = self.target - angle
        c = self.cfg
        u = c.kp * e + c.ki * self.integral
        if abs(u) < c.limit or u * e < 0.0:      # anti-windup: integrate only off the limit, or back from it
            self.integral += e * self.dt
        return max(-c.limit, min(c.limit, c.kp * e + c.ki * self.integral))
