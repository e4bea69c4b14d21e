"""Wheel loader load mass from the raise pressure and the boom angle, M_L = f(p_WR, beta_rel) (seed 9.2).

At rest the lift cylinders hold the boom and bucket: F(p_WR) dL/dbeta = g sum_i m_i dz_i/dbeta, with
F = p_WR A_R - p_L A_L and the rod side near tank (the seed's one-sensor argument, 10.1: p_L A_L is
small against p_WR A_R; ``rod_pressure`` is the residual assumed there). Solved for the load at the
bucket's centre of gravity:

    M_L = (F dL/dbeta / g - m_boom dz_boom/dbeta) / dz_bkt/dbeta - m_bucket                    (9.2)

with the kinematics of the same machine description the plant uses. Where the rod side is measured
too, its pressure replaces the residual: driving on a rough road the locked rod chamber dips below
tank, its anti-cavitation check refills it, and its mean pressure creeps up by tens of bar - with
it the raise pressure that holds the same load (a one-sensor estimate read 25 % heavy there).
:func:`load_table` tabulates it
over (p_WR, beta_rel), the lookup-table form (seed 4.10-4.11) a commissioning engineer would fill
from weighed loads instead. :class:`LoaderLoadEstimator` re-estimates while the lever has been at zero
for ``settle_s``, from the means over that time (the ride shakes the pressure by tens of bar; its mean
is the static pressure), holds the estimate while the boom moves, and starts at zero (H9 step 1).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from hydrodamp_common.wheel_loader import (
    WheelLoader,
    beta_range,
    boom_gravity_moment,
    cylinder_length_lever,
    lift_rate,
    piston_areas,
)


def static_load(m: WheelLoader, p_raise: float, beta: float, rod_pressure: float = 5e5) -> float:
    """Eq. 9.2 from the static balance of the boom (kg; may be negative for a pressure below the empty bucket's)."""
    _, lever = cylinder_length_lever(m.boom.cylinder, beta)
    a_r, a_l = piston_areas(m.boom.cylinder)
    force = p_raise * a_r - rod_pressure * a_l
    return (force * lever - boom_gravity_moment(m, beta, load=0.0)) / (m.gravity * lift_rate(beta, m.bucket.position))


def load_table(m: WheelLoader, pressures_bar: np.ndarray | None = None, angles_deg: np.ndarray | None = None,
               rod_pressure: float = 5e5) -> RegularGridInterpolator:
    """M_L over (p_WR [Pa], beta_rel [rad]) on a grid, linear in between (seed 4.10-4.11)."""
    lo, hi = beta_range(m.boom.cylinder)
    p = np.asarray(pressures_bar if pressures_bar is not None else np.linspace(0, 250, 26), float) * 1e5
    b = np.radians(angles_deg) if angles_deg is not None else np.linspace(lo, hi, 31)
    values = np.array([[static_load(m, pi, bi, rod_pressure) for bi in b] for pi in p])
    return RegularGridInterpolator((p, b), values, bounds_error=False, fill_value=None)


@dataclass
class LoaderLoadState:
    mass: float = 0.0            # kg, the estimate (0 at start-up)
    settled: bool = False        # an estimate from a rest period exists
    updates: int = 0


class LoaderLoadEstimator:
    def __init__(self, m: WheelLoader, dt: float, settle_s: float = 1.0, table: RegularGridInterpolator | None = None,
                 rod_pressure: float = 5e5):
        self.m, self.dt = m, dt
        self.rod_pressure = rod_pressure
        a_r, a_l = piston_areas(m.boom.cylinder)
        self.area_ratio = a_l / a_r
        self.n = max(2, int(round(settle_s / dt)))
        self.table = table or load_table(m, rod_pressure=rod_pressure)
        self.window: deque = deque()
        self.sums = [0.0, 0.0]            # running sums over the window: a 500 Hz node must not re-add 1500 samples
        # M_L is a slow scheduling variable: the table (~50 us a lookup) is read at most every 0.1 s
        self.every = max(1, int(round(0.1 / dt)))
        self._since_update = 0
        self.state = LoaderLoadState()

    def step(self, lever: float, p_raise: float, beta: float, p_lower: float | None = None) -> LoaderLoadState:
        """``p_lower`` (Pa), if the rod side is measured: the table's residual rod pressure is then
        replaced by it (the force it takes off, moved to an equivalent raise pressure)."""
        if lever != 0.0 or not (math.isfinite(p_raise) and math.isfinite(beta)):
            self.window.clear()                 # the boom moves (or a sensor fails): hold the estimate
            self.sums = [0.0, 0.0]
            return self.state
        if p_lower is not None and math.isfinite(p_lower):
            p_raise = p_raise - (p_lower - self.rod_pressure) * self.area_ratio
        self.window.append((p_raise, beta))
        self.sums[0] += p_raise
        self.sums[1] += beta
        if len(self.window) > self.n:
            p_old, b_old = self.window.popleft()
            self.sums[0] -= p_old
            self.sums[1] -= b_old
        self._since_update += 1
        if len(self.window) == self.n and (not self.state.settled or self._since_update >= self.every):
            self._since_update = 0
            p, b = self.sums[0] / self.n, self.sums[1] / self.n
            mass = float(self.table([[p, b]])[0])
            self.state.mass = max(0.0, min(mass, self.m.load.max_mass * 1.5))
            self.state.settled = True
            self.state.updates += 1
        return self.state
