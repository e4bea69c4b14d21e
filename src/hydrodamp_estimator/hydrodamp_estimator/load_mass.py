"""Load mass from static equilibrium, block H7 (seed 4.2.7, Eq. 4.4-4.6).

At rest the cylinder torques balance gravity: tau_k(p_Ce, p_Cr, x) + tau_g,k(q, M_L) = 0. The chain's
gravity torque is linear in the tip load, tau_g = tau_g0(q) + M_L tau_g1(q), both from the potential
torques of the same planar chain as the plant, so M_L follows in closed form per section.
:class:`LoadMassEstimator` keeps the estimate: zero at start-up (step 1), updated from every
quasi-static stretch where a section's two chamber pressures are known (steps 3 and 5).
"""
from __future__ import annotations

import numpy as np

from hydrodamp_plant.boom_model import chain_arrays
from hydrodamp_plant.machine import Machine
from hydrodamp_plant.planar_chain import gravity_torques


class GravityModel:
    """tau_g0(q), tau_g1(q) per joint (planar_chain.gravity_torques; tested against -dV/dq)."""

    def __init__(self, machine: Machine):
        self.links, self.base = chain_arrays(machine)
        self.g = machine.gravity

    def torques(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return gravity_torques(np.asarray(q, float), self.links, self.base[0], self.base[1], self.g)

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
    """H7: M_L = 0 at start-up (step 1), then re-estimated in every stretch where a section's two
    chamber pressures are known (steps 3 and 5): once the stretch has lasted ``settle_time`` (the
    pressures settle after the change), Eq. 4.4 on its quasi-static samples, averaged exponentially
    with ``time_constant`` so that the ringing after a stop fades out of the estimate as it decays."""

    def __init__(self, machine: Machine, dt: float, settle_time: float = 0.3, min_samples: int = 10,
                 max_factor: float = 1.5, time_constant: float = 0.25):
        self.gravity = GravityModel(machine)
        self.dt = dt
        self.settle = settle_time
        self.min_samples = min_samples
        self.alpha = 1.0 - np.exp(-dt / time_constant)
        self.max_mass = max_factor * max(machine.load.max_mass, 1.0)
        self.mass = 0.0
        self.settled = False
        self._acc, self._n, self._age = 0.0, 0, 0.0

    def reset(self) -> None:
        self.mass, self.settled = 0.0, False
        self._acc, self._n, self._age = 0.0, 0, 0.0

    def update(self, q: np.ndarray, k: int, tau_cyl: float | None, quasi_static: bool,
               torques: tuple[np.ndarray, np.ndarray] | None = None) -> float:
        """One sample. ``tau_cyl``: section k's cylinder torque (hydraulic force less friction, times
        the moment arm) when both its chamber pressures are known, else None (the stretch ends).
        ``torques``: the gravity torques (tau_g0, tau_g1) at q if the caller has them already."""
        if tau_cyl is None:
            self._acc, self._n, self._age = 0.0, 0, 0.0
            return self.mass
        self._age += self.dt
        if self._age < self.settle or not quasi_static:
            return self.mass
        t0, t1 = self.gravity.torques(q) if torques is None else torques
        if abs(t1[k]) < 1.0:                 # the load does not load this joint: no information
            return self.mass
        m = mass_from_equilibrium(tau_cyl, t0[k], t1[k])
        # the first samples of a stretch start the average, later ones follow it exponentially
        self._n += 1
        self._acc = m if self._n == 1 else self._acc + max(self.alpha, 1.0 / self._n) * (m - self._acc)
        if self._n >= self.min_samples:
            self.mass = float(np.clip(self._acc, 0.0, self.max_mass))
            self.settled = True
        return self.mass
