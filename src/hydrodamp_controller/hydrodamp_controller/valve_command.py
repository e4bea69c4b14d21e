"""Valve command shaping: lever plus damping correction -> coil current, through the section's metering map.

The valve meters nothing inside its overlap, follows the shaped region of its edges, and saturates
(seed 7.5.1, Fig. 60; Eq. 6.11 A = f(i_n)):

    m(i) = A(|i|) / A_max = shape(u),  u = (|i| - start) / (end - start)   for start < |i| < end,
    m = 0 below ``start``, 1 above ``end``; signed like i.

The damping correction is a demand for metered opening Delta m (the share of the full opening), not
for current: the current that realises it is found through the inverse of the same map,

    i = C_n                                  if Delta m = 0     (the lever passes as it is)
    i = sign(m) m^-1(|m|),  m = m(C_n) + Delta m                else,

so a correction inside the overlap jumps it (with the lever at rest the correction is all that
meters), one at the saturated top acts at once (the lever's current beyond ``end`` opens nothing
more), and authority and slew limits on Delta m (:mod:`supervisor`) can never confine a correction
inside the overlap. The output stays in [-1, 1]. The raise direction (i > 0) inverts the section's
supply-to-workport edge (meter-in to the raise chamber), the lower direction its workport-to-tank
edge (meter-out of the raise chamber, which carries the load); one source of truth, the machine
description. ``overlap`` overrides the edges' ``start`` (a schedule's ``valve_overlap``).

With the lever at rest the correction is all that meters, and the two directions do not pass the
same oil for the same opening: lowering meters the raise chamber's oil to tank across its whole
pressure, q = c_d A_WT m sqrt(2 p_WR / rho), while raising gets what the supply lets through - on a
post-compensated load-sensing section q = c_d A_PW m sqrt(2 Delta p_m / rho) (seed 9.2.2), on an
open-centre section nothing until the centre bypass has closed far enough for the pump to reach
p_WR, then about Q_P - c_d A_PT(i) sqrt(2 p_WR / rho). A correction that swings about zero would
rectify into a sinking boom. At rest (the lever inside the overlap) the demand is therefore a demand
for *flow*, Delta m times the raise path's capacity Q_ref (the pump's flow Q_P on an open-centre
section, c_d A_PW,max sqrt(2 Delta p_m / rho) on a compensated one), and each direction's current
is the one that passes that flow at the measured p_WR (:class:`OpenCentreAtRest`,
:class:`CompensatedAtRest`): equal demands move equal oil up and down. This generalises the
schedule's ``lowering_balance`` (the compensated case's lowering side alone), which only a
controller built without a machine description still applies.

The inverse is a table of the shape polynomial on a fine grid of u (monotone: the description's
loader checks it) read by bisection and linear interpolation: the per-sample cost is two table searches, and a
table keeps the controller's step free of root-finding.
"""
from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

TABLE_POINTS = 401     # u grid of the inverse: the shape's interpolation error < 1e-5 of the opening


@dataclass(frozen=True)
class EdgeMap:
    """One metering edge, normalised: opening m in [0, 1] against |i_n|."""
    start: float
    end: float
    coeffs: tuple[float, float, float, float]       # shape(u) = c1 u + c2 u^2 + c3 u^3 + c4 u^4

    def __post_init__(self) -> None:
        if not 0.0 <= self.start < self.end <= 1.0:
            raise ValueError(f"edge start {self.start!r}, end {self.end!r}: need 0 <= start < end <= 1")
        u = np.linspace(0.0, 1.0, TABLE_POINTS)
        c1, c2, c3, c4 = self.coeffs
        m = u * (c1 + u * (c2 + u * (c3 + u * c4)))
        if np.any(np.diff(m) < -1e-12) or abs(m[-1] - 1.0) > 1e-6:
            raise ValueError(f"edge shape {self.coeffs}: must rise from 0 to 1")
        # python lists, read by bisect: np.interp on one scalar costs more than the search itself
        object.__setattr__(self, "_u", u.tolist())
        object.__setattr__(self, "_m", np.maximum.accumulate(m).tolist())

    def opening(self, i_abs: float) -> float:
        """m(|i|) in [0, 1]: valve_characteristic.edge_area / A_max, written out in Python because
        a numba function's dispatch from a Python caller costs more than the polynomial (0.34 us
        against 0.23 per call, on the controller's step)."""
        if i_abs <= self.start:
            return 0.0
        if i_abs >= self.end:
            return 1.0
        u = (i_abs - self.start) / (self.end - self.start)
        c1, c2, c3, c4 = self.coeffs
        return u * (c1 + u * (c2 + u * (c3 + u * c4)))

    def current(self, m: float) -> float:
        """|i| that opens the edge to m in (0, 1]; 0 for m <= 0."""
        if m <= 0.0:
            return 0.0
        if m >= 1.0:
            return self.end
        ms, us = self._m, self._u
        j = min(bisect_right(ms, m), len(ms) - 1)
        m0, m1 = ms[j - 1], ms[j]
        u = us[j - 1] if m1 == m0 else us[j - 1] + (us[j] - us[j - 1]) * (m - m0) / (m1 - m0)
        return self.start + (self.end - self.start) * u


class AtRest:
    """The current that passes a flow demand with the lever at rest (see the module docstring)."""

    def __init__(self, raise_edge: EdgeMap, lower_edge: EdgeMap, a_lower_max: float, cd: float, rho: float,
                 p_tank: float, q_ref: float):
        self.raise_edge, self.lower_edge = raise_edge, lower_edge
        self.a_lower_max, self.k = a_lower_max, cd * math.sqrt(2.0 / rho)
        self.p_tank, self.q_ref = p_tank, q_ref

    def lowering(self, demand: float, p_raise: float) -> float:
        """Current (< 0) that lets |demand| Q_ref out of the raise chamber at p_WR."""
        dp = max(p_raise - self.p_tank, 1e4)           # 0.1 bar: an unloaded chamber still drains
        m = -demand * self.q_ref / (self.k * self.a_lower_max * math.sqrt(dp))
        return -self.lower_edge.current(min(m, 1.0))

    def raising(self, demand: float, p_raise: float) -> float:
        raise NotImplementedError

    def current(self, demand: float, p_raise: float) -> float:
        if demand == 0.0:
            return 0.0
        return self.raising(demand, p_raise) if demand > 0.0 else self.lowering(demand, p_raise)


class CompensatedAtRest(AtRest):
    """Post-compensated load-sensing section: raising passes c_d A_PW(m) sqrt(2 Delta p_m / rho)
    whatever the load, so the raise current is the opening's own; Q_ref is its full-open flow."""

    def raising(self, demand: float, p_raise: float) -> float:
        return self.raise_edge.current(min(demand, 1.0))


class OpenCentreAtRest(AtRest):
    """Open-centre section on a constant-flow supply Q_P: the raise chamber gets oil only once the
    closing centre bypass A_PT(i) makes the pump exceed p_WR; then it gets about the pump's flow
    less what the bypass passes at p_WR, q = Q_P - c_d A_PT(i) sqrt(2 p_WR / rho). The raise current
    for a demand q = Delta m Q_P solves that for A_PT (the bypass edge's inverse), at least the
    supply edge's overlap."""

    def __init__(self, raise_edge: EdgeMap, lower_edge: EdgeMap, bypass: EdgeMap, a_bypass_max: float,
                 a_lower_max: float, cd: float, rho: float, p_tank: float, q_pump: float):
        super().__init__(raise_edge, lower_edge, a_lower_max, cd, rho, p_tank, q_pump)
        self.bypass, self.a_bypass_max = bypass, a_bypass_max

    def raising(self, demand: float, p_raise: float) -> float:
        dp = max(p_raise - self.p_tank, 1e4)
        a_pt = (1.0 - min(demand, 1.0)) * self.q_ref / (self.k * math.sqrt(dp))
        closed = 1.0 - min(a_pt / self.a_bypass_max, 1.0)       # the share of the bypass that must close
        i = self.bypass.current(closed) if closed > 0.0 else 0.0
        # the supply edge must open too: at least as far as the demand asks of its own opening
        return max(i, self.raise_edge.current(min(demand, 1.0)))


class MeteringMap:
    """The section's two edges: raise (i > 0) and lower (i < 0); ``at_rest`` balances the flows
    while the lever is inside the overlap (None: the opening map there too)."""

    def __init__(self, raise_edge: EdgeMap, lower_edge: EdgeMap, at_rest: AtRest | None = None):
        self.raise_edge, self.lower_edge, self.at_rest = raise_edge, lower_edge, at_rest

    @classmethod
    def of_valve(cls, valve, overlap: float | None = None, machine=None) -> "MeteringMap":
        """From a machine description's valve (``supply_to_workport``, ``workport_to_tank``);
        ``overlap`` (a schedule's override) replaces both edges' start. With the ``machine`` (its
        fluid and supply) the map balances the flows at rest: a post-compensated section (the
        loader's ``margin``, or a ``load_sensing`` supply), or an open-centre valve (an ``open_centre``
        edge) on a constant-flow supply."""
        def edge(e):
            start = e.start if overlap is None else overlap
            return EdgeMap(start, e.end, tuple(float(c) for c in e.shape))
        up, down = edge(valve.supply_to_workport), edge(valve.workport_to_tank)
        at_rest = None
        if machine is not None:
            f = machine.fluid
            a_low = valve.workport_to_tank.max_area
            p_tank = getattr(getattr(machine, "supply", None), "tank_pressure", 0.0)
            supply = getattr(machine, "supply", None)
            # the compensated margin: the loader's section carries it, a load-sensing supply states it
            margin = getattr(valve, "margin", None)
            if supply is not None and supply.kind == "load_sensing":
                margin = supply.margin
            if margin is not None:
                q_ref = f.discharge_coefficient * valve.supply_to_workport.max_area * math.sqrt(2.0 * margin / f.density)
                at_rest = CompensatedAtRest(up, down, a_low, f.discharge_coefficient, f.density, p_tank, q_ref)
            elif getattr(valve, "open_centre", None) is not None and supply is not None:
                oc = valve.open_centre
                bypass = EdgeMap(oc.start, oc.end, tuple(float(c) for c in oc.shape))
                at_rest = OpenCentreAtRest(up, down, bypass, oc.max_area, a_low, f.discharge_coefficient, f.density,
                                           p_tank, supply.flow)
        return cls(up, down, at_rest)

    @classmethod
    def linear(cls, overlap: float = 0.0, end: float = 1.0) -> "MeteringMap":
        """Opening linear in the current between ``overlap`` and ``end`` (a valve without a description)."""
        e = EdgeMap(overlap, end, (1.0, 0.0, 0.0, 0.0))
        return cls(e, e)

    def opening(self, i: float) -> float:
        """Signed opening m(i) in [-1, 1]."""
        if i >= 0.0:
            return self.raise_edge.opening(min(i, 1.0))
        return -self.lower_edge.opening(min(-i, 1.0))

    def current(self, m: float) -> float:
        """Signed current that opens to m in [-1, 1] (0 for m = 0)."""
        if m > 0.0:
            return self.raise_edge.current(m)
        if m < 0.0:
            return -self.lower_edge.current(-m)
        return 0.0

    def command(self, lever: float, demand: float, p_raise: float = math.nan) -> float:
        """The coil current for the operator's lever C_n and a correction demand Delta m: an opening,
        or with the lever at rest and the raise workport's pressure p_WR (Pa) known, a flow."""
        lever = min(max(lever, -1.0), 1.0) if lever == lever else 0.0
        if demand == 0.0:
            return lever
        if self.at_rest is not None and p_raise == p_raise and self.inside_overlap(lever):
            return self.at_rest.current(min(max(demand, -1.0), 1.0), p_raise)
        m = self.opening(lever) + demand
        return self.current(min(max(m, -1.0), 1.0))

    def overlap(self, direction: float) -> float:
        return self.raise_edge.start if direction >= 0.0 else self.lower_edge.start

    def inside_overlap(self, lever: float) -> bool:
        """The lever alone meters nothing (at rest, or inside the edges' overlap)."""
        return (lever >= 0.0 and lever <= self.raise_edge.start) or (lever < 0.0 and -lever <= self.lower_edge.start)


def metering_maps(machine, overlap: float | None = None) -> list[MeteringMap]:
    """Every section's map from a machine description (crane, excavator, wheel loader alike),
    flows balanced at rest."""
    return [MeteringMap.of_valve(s.valve, overlap, machine) for s in machine.sections]

