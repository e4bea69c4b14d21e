"""Workport flows from valve current and pressures (seed 6.4.1, Eq. 6.20-6.23; 6.2 for the crane).

The spool follows the current through the reduced second-order lag H(s) of Eq. 6.20 (15 Hz, 0.85,
seed 7.5.1), discretised with scipy's zero-order hold and run as a two-state recursion per sample.
Metering areas come from the same machine description and the same functions as the plant
(``hydrodamp_plant.valve_characteristic``), the orifice law from ``hydrodamp_plant.orifice``.

Two sensor sets:
- ``full``: supply and tank pressure measured (the general case of 6.4): Eq. 6.21-6.23 directly;
- ``workport``: only p_WR, p_WL. The crane's supply delivers a constant flow (6.2), so p_P is the
  pressure at which that flow splits between the open centre (series of all sections) and the
  metering edges to the workports; solved per sample by bisection (monotone in p_P). A
  load-sensing supply holds p_P at the highest fed workport plus its margin, and the post-compensated
  sections meter c_d A(y) sqrt(2 margin / rho) (shared out when the pump's flow does not suffice).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.signal import cont2discrete

from hydrodamp_common.machine import Machine, Valve
from hydrodamp_common.orifice import orifice_flow
from hydrodamp_common.valve_characteristic import edge_area, open_centre_area


class SpoolLag:
    """y/i_n = w^2 / (s^2 + 2 zeta w s + w^2) (Eq. 6.20), exact ZOH discretisation at dt."""

    def __init__(self, frequency_hz: float, damping: float, dt: float, n: int):
        w = 2 * math.pi * frequency_hz
        a = np.array([[0.0, 1.0], [-w * w, -2 * damping * w]])
        b = np.array([[0.0], [w * w]])
        ad, bd, *_ = cont2discrete((a, b, np.array([[1.0, 0.0]]), np.zeros((1, 1))), dt, method="zoh")
        self.ad, self.bd = ad, bd[:, 0]
        self._c = (*ad.ravel().tolist(), *bd[:, 0].tolist())   # scalars: numpy's overhead dominates at 2x2
        self.x = np.zeros((n, 2))

    def reset(self) -> None:
        self.x[:] = 0.0

    def step(self, current: np.ndarray) -> np.ndarray:
        """Advance one sample with the current held (ZOH); returns the spool positions y (normalised)."""
        a00, a01, a10, a11, b0, b1 = self._c
        x = self.x
        for k in range(x.shape[0]):
            u = min(1.0, max(-1.0, float(current[k])))
            y, yd = float(x[k, 0]), float(x[k, 1])
            x[k, 0] = a00 * y + a01 * yd + b0 * u
            x[k, 1] = a10 * y + a11 * yd + b1 * u
        return x[:, 0].copy()


def _edge_args(valve: Valve, name: str) -> tuple:
    e = getattr(valve, name)
    return (e.max_area, e.start, e.end, *e.shape)


@dataclass(frozen=True)
class FlowParams:
    """What the flow model needs of one section, in SI, read from the machine description."""
    supply_edge: tuple
    tank_edge: tuple
    centre_edge: tuple


def flow_params(machine: Machine) -> list[FlowParams]:
    def centre(v):     # a closed-centre (load-sensing) valve has no open-centre edge: area 0
        return _edge_args(v, "open_centre") if v.open_centre is not None else (0.0,) * 7
    return [FlowParams(_edge_args(s.valve, "supply_to_workport"), _edge_args(s.valve, "workport_to_tank"),
                       centre(s.valve)) for s in machine.sections]


@njit(cache=True)
def section_flows(y: float, p_p: float, p_t: float, p_wr: float, p_wl: float, pe: tuple, te: tuple,
                  cd: float, rho: float, dp_tr: float, dp_cap: float = math.inf, share: float = 1.0) -> tuple:
    """(Q_R, Q_L): flows out of the valve into the raise and lower lines (Eq. 6.21-6.23), m^3/s.
    ``dp_cap``: a post-compensated section's metering drop at most (its margin); ``share``: the
    section's share of its metered flow when the pump's does not suffice."""
    ya = min(abs(y), 1.0)
    a_pw = edge_area(ya, pe[0], pe[1], pe[2], pe[3], pe[4], pe[5], pe[6])
    a_wt = edge_area(ya, te[0], te[1], te[2], te[3], te[4], te[5], te[6])
    if y >= 0.0:
        return (share * orifice_flow(a_pw, min(p_p - p_wr, dp_cap), cd, rho, dp_tr),
                -orifice_flow(a_wt, p_wl - p_t, cd, rho, dp_tr))
    return (-orifice_flow(a_wt, p_wr - p_t, cd, rho, dp_tr),
            share * orifice_flow(a_pw, min(p_p - p_wl, dp_cap), cd, rho, dp_tr))


@njit(cache=True)
def supply_pressure_constant_flow(q_supply: float, y: np.ndarray, p_wr: np.ndarray, p_wl: np.ndarray,
                                  p_t: float, p_relief: float, pe: np.ndarray, ce: np.ndarray,
                                  cd: float, rho: float, dp_tr: float) -> float:
    """p_P that passes the constant supply flow through the open centres and the metering edges (6.2).

    ``pe`` and ``ce`` are (N, 7) rows of the supply and open-centre edges. Above the relief setting the
    relief takes the rest, so the answer is capped there.
    """
    n = y.shape[0]
    inv = 0.0
    closed = False
    for k in range(n):
        ya = min(abs(y[k]), 1.0)
        a = open_centre_area(ya, ce[k, 0], ce[k, 1], ce[k, 2], ce[k, 3], ce[k, 4], ce[k, 5], ce[k, 6])
        if a <= 1e-12:
            closed = True
        else:
            inv += 1.0 / (a * a)
    a_centre = 0.0 if closed else 1.0 / math.sqrt(inv)
    lo, hi = p_t, p_relief
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        q = orifice_flow(a_centre, mid - p_t, cd, rho, dp_tr)
        for k in range(n):
            ya = min(abs(y[k]), 1.0)
            a_pw = edge_area(ya, pe[k, 0], pe[k, 1], pe[k, 2], pe[k, 3], pe[k, 4], pe[k, 5], pe[k, 6])
            pw = p_wr[k] if y[k] >= 0.0 else p_wl[k]
            q += orifice_flow(a_pw, mid - pw, cd, rho, dp_tr)
        if q < q_supply:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


class WorkportFlowModel:
    """Block 1 of Fig. 45: Q = [Q_R, Q_L] per section from i_n and the measured pressures."""

    def __init__(self, machine: Machine, dt: float, sensors: str = "workport"):
        if sensors not in ("workport", "full"):
            raise ValueError(f"sensors: {sensors!r}: must be 'workport' or 'full'")
        self.sensors = sensors
        v0 = machine.sections[0].valve
        self.lag = SpoolLag(v0.spool_frequency, v0.spool_damping, dt, len(machine.sections))
        f = machine.fluid
        self.cd, self.rho, self.dp_tr = f.discharge_coefficient, f.density, f.laminar_transition
        sup = machine.supply
        self.q_supply, self.p_relief = sup.flow, sup.relief_pressure
        self.p_tank = sup.tank_pressure
        self.load_sensing = sup.kind == "load_sensing"
        self.margin, self.standby = sup.margin, sup.standby_pressure
        fp = flow_params(machine)
        self.pe = np.array([p.supply_edge for p in fp])
        self.te = np.array([p.tank_edge for p in fp])
        self.ce = np.array([p.centre_edge for p in fp])
        self._pe_t = [tuple(r) for r in self.pe]
        self._te_t = [tuple(r) for r in self.te]
        self.spool = np.zeros(len(fp))
        self.p_supply = self.p_tank

    def reset(self) -> None:
        self.lag.reset()

    def step(self, current: np.ndarray, p_wr: np.ndarray, p_wl: np.ndarray,
             p_supply: float | None = None, p_tank: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        y = self.lag.step(np.asarray(current, float))
        self.spool = y
        # workport sensors only: supply and tank readings are not part of the set, even if given
        full = self.sensors == "full"
        p_t = p_tank if full and p_tank is not None else self.p_tank
        dp_cap, share = math.inf, 1.0
        if full and p_supply is not None:
            p_p = p_supply
        elif self.load_sensing:
            p_p, share = self._load_sensing(y, p_wr, p_wl)
        else:
            p_p = supply_pressure_constant_flow(self.q_supply, y, p_wr, p_wl, p_t, self.p_relief,
                                                self.pe, self.ce, self.cd, self.rho, self.dp_tr)
        if self.load_sensing:
            dp_cap = self.margin
        self.p_supply = p_p
        q_r = np.empty(len(y))
        q_l = np.empty(len(y))
        for k in range(len(y)):
            q_r[k], q_l[k] = section_flows(y[k], p_p, p_t, p_wr[k], p_wl[k], self._pe_t[k], self._te_t[k],
                                           self.cd, self.rho, self.dp_tr, dp_cap, share)
        return q_r, q_l

    def _load_sensing(self, y: np.ndarray, p_wr: np.ndarray, p_wl: np.ndarray) -> tuple[float, float]:
        """(p_P, the sections' share of their metered flow) of the load-sensing pump: p_P at the
        highest fed workport plus the margin (standby to cut-off), the flow shared out beyond Q_P."""
        p_ls, fed = self.standby - self.margin, []
        for k in range(len(y)):
            ya = min(abs(y[k]), 1.0)
            a = edge_area(ya, *self._pe_t[k])
            if a > 0.0:
                pw = p_wr[k] if y[k] >= 0.0 else p_wl[k]
                p_ls = max(p_ls, pw)
                fed.append((a, pw))
        p_p = min(max(p_ls + self.margin, self.standby), self.p_relief)
        q = sum(orifice_flow(a, min(p_p - pw, self.margin), self.cd, self.rho, self.dp_tr) for a, pw in fed)
        return p_p, (1.0 if q <= self.q_supply or q <= 0.0 else self.q_supply / q)
