"""Load mass from static equilibrium, block H7 (seed 4.2.7, Eq. 4.4-4.6).

At rest the cylinder torques balance gravity: tau_k(p_Ce, p_Cr, x) + tau_g,k(q, M_L) = 0. The chain's
gravity torque is linear in the tip load, tau_g = tau_g0(q) + M_L tau_g1(q), both from the potential
energy of the same planar chain as the plant (-dV/dq), so M_L follows in closed form per section.
:class:`LoadMassEstimator` keeps the estimate: zero at start-up (step 1), updated from every
quasi-static stretch where a section's two chamber pressures are known (steps 3 and 5).
"""
from __future__ import annotations

import numpy as np

from hydrodamp_plant.boom_model import pack
from hydrodamp_plant.machine import Machine
from hydrodamp_plant.planar_chain import potential_energy


class GravityModel:
    """tau_g0(q), tau_g1(q) per joint by central differences of the potential energy."""

    def __init__(self, machine: Machine):
        _, sp = pack(machine)
        self.links = np.ascontiguousarray(sp[:, :5])
        self.base = np.array(machine.stand_pivot)
        self.g = machine.gravity

    def torques(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h = 1e-6
        n = len(q)
        t0, t1 = np.zeros(n), np.zeros(n)
        for k in range(n):
            qp, qm = np.array(q, float), np.array(q, float)
            qp[k] += h
            qm[k] -= h
            v0p, v0m = (potential_energy(x, self.links, self.base, 0.0, self.g) for x in (qp, qm))
            v1p, v1m = (potential_energy(x, self.links, self.base, 1.0, self.g) for x in (qp, qm))
            t0[k] = -(v0p - v0m) / (2 * h)
            t1[k] = -((v1p - v1m) - (v0p - v0m)) / (2 * h)
        return t0, t1

    def bore_pressure_for(self, q: np.ndarray, k: int, mass: float, p_cr: float, a_e: float, a_r: float,
                          lever: float) -> float:
        """Bore-chamber pressure that holds section k statically with load ``mass`` (H8 at rest)."""
        t0, t1 = self.torques(q)
        force = -(t0[k] + mass * t1[k]) / lever
        return (force + p_cr * a_r) / a_e


def mass_from_equilibrium(tau_cyl: float, tau_g0: float, tau_g1: float) -> float:
    """Solve tau_cyl + tau_g0 + M_L tau_g1 = 0 (Eq. 4.4 at rest) for M_L."""
    return -(tau_cyl + tau_g0) / tau_g1


class LoadMassEstimator:
    """H7: M_L = 0 at start-up, then the average of the quasi-static stretches since the last change."""

    def __init__(self, machine: Machine, dt: float, settle_time: float = 0.4, max_factor: float = 1.5):
        self.gravity = GravityModel(machine)
        self.dt = dt
        self.settle = settle_time
        self.max_mass = max_factor * max(machine.load.max_mass, 1.0)
        self.mass = 0.0
        self.settled = False
        self._acc = 0.0
        self._n = 0
        self._quiet = 0.0

    def reset(self) -> None:
        self.mass, self.settled, self._acc, self._n, self._quiet = 0.0, False, 0.0, 0, 0.0

    def update(self, q: np.ndarray, k: int, tau_cyl: float | None) -> float:
        """One sample: ``tau_cyl`` is section k's cylinder torque when both chambers are known and
        the section is quasi-static, else None (which ends the current stretch)."""
        if tau_cyl is None:
            if self._n:
                self.settled = True
            self._quiet, self._acc, self._n = 0.0, 0.0, 0
            return self.mass
        self._quiet += self.dt
        if self._quiet < self.settle:        # let the pressures settle after the change (step 3)
            return self.mass
        t0, t1 = self.gravity.torques(q)
        if abs(t1[k]) < 1.0:                 # the load does not load this joint: no information
            return self.mass
        m = mass_from_equilibrium(tau_cyl, t0[k], t1[k])
        self._acc += m
        self._n += 1
        self.mass = float(np.clip(self._acc / self._n, 0.0, self.max_mass))
        return self.mass
