"""Load mass from static equilibrium, block H7 (seed 4.2.7, Eq. 4.4-4.6).

At rest the cylinder torques balance gravity: tau_k(p_Ce, p_Cr, x) + tau_g,k(q, M_L) = 0. The chain's
gravity torque is linear in the tip load, tau_g = tau_g0(q) + M_L tau_g1(q), both from the potential
torques of the same planar chain as the plant, so M_L follows in closed form per section.
:class:`LoadMassEstimator` keeps the estimate: zero at start-up (step 1), updated from every
quasi-static stretch where a section's two chamber pressures are known (steps 3 and 5).
"""
from __future__ import annotations

import numpy as np

from hydrodamp_common.machine import Machine
from hydrodamp_common.planar_chain import chain_arrays, gravity_torques, mass_matrices


class GravityModel:
    """tau_g0(q), tau_g1(q) per joint (planar_chain.gravity_torques; tested against -dV/dq)."""

    def __init__(self, machine: Machine):
        self.links, self.base = chain_arrays(machine)
        self.g = machine.gravity

    def torques(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return gravity_torques(np.asarray(q, float), self.links, self.base[0], self.base[1], self.g)



class LoadMassEstimator:
    """H7: M_L = 0 at start-up (step 1), then re-estimated in every stretch where a section's two
    chamber pressures are known (steps 3 and 5: at rest once the pressures have settled, and while
    the boom moves steadily).

    On a crane with counterbalance valves those stretches ring: the instantaneous Eq. 4.4 without its
    inertia term swings by +/-1200 kg-equivalent at 2-4 Hz while lowering, and a plain average over a
    stretch that does not span whole periods is off by ~100 kg. So Eq. 4.4 is integrated over the
    stretch [t_s, t]: int (T_r + T_L + T_A + T_c) dt = I (omega(t) - omega(t_s)) with I = I_0 + M_L I_1
    (Eq. 4.5, the chain's mass matrix, linear in the tip load) and T_L = M_L tau_g1 (4.6), which is
    linear in M_L again:

        M_L = -(int (tau_cyl + tau_g0) dt - I_0 d_omega) / (int tau_g1 dt - I_1 d_omega)

    At rest d_omega = 0 and this is the seed's steady-state solution. A stretch starts counting
    ``settle_time`` after it begins (the pressures settle after the change) and gives an estimate
    once it has lasted ``min_time`` more; the last estimate is kept between stretches.
    """

    def __init__(self, machine: Machine, dt: float, settle_time: float = 0.2, min_time: float = 0.3,
                 max_factor: float = 1.5, omega_delay: int = 0):
        self.gravity = GravityModel(machine)
        self.friction = [s.cylinder.viscous_friction for s in machine.sections]
        self.dt = dt
        self.settle = settle_time
        self.min_time = min_time
        self.max_mass = max_factor * max(machine.load.max_mass, 1.0)
        self.mass = 0.0
        self.settled = False
        # omega comes from the motion filter, late by its group delay (``omega_delay`` samples); the
        # torques wait in a delay line so that both sides of the balance describe the same instant
        self._delay = np.zeros((max(int(omega_delay), 0) + 1, 6))
        self._end_stretch()

    def reset(self) -> None:
        self.mass, self.settled = 0.0, False
        self._end_stretch()

    def _end_stretch(self) -> None:
        self._age = 0.0
        self._k = -1
        self._sum_y = self._sum_g = self._sum_i0 = self._sum_i1 = 0.0
        self._n = 0
        self._omega0 = 0.0
        self._x_prev = 0.0
        self._fill = 0

    def update(self, q: np.ndarray, k: int, tau_hyd: float | None, stroke: float = 0.0, lever: float = 1.0,
               omega: float = 0.0, torques: tuple[np.ndarray, np.ndarray] | None = None) -> float:
        """One sample. ``tau_hyd``: section k's hydraulic torque (p_Ce A_e - p_Cr A_r) times the moment
        arm ``lever`` when both its chamber pressures are known, else None (the stretch ends);
        ``stroke``: its unfiltered stroke (m; the viscous friction's integral is c dx, lag-free);
        ``omega``: its filtered joint rate (rad/s). ``torques``: (tau_g0, tau_g1) at q if known."""
        if tau_hyd is None or k != self._k:
            self._end_stretch()
            if tau_hyd is None:
                return self.mass
            self._k = k
        self._age += self.dt
        t0, t1 = self.gravity.torques(q) if torques is None else torques
        m0, m1 = mass_matrices(np.asarray(q, float), self.gravity.links, self.gravity.base[0], self.gravity.base[1])
        d = self._delay
        d[1:] = d[:-1]
        d[0] = (tau_hyd + t0[k], t1[k], m0[k, k], m1[k, k], stroke, lever)
        self._fill += 1
        if self._age < self.settle or self._fill < len(d):
            return self.mass
        y, g, i0, i1, x, lev = d[-1]
        if self._n == 0:
            self._omega0, self._x_prev = omega, x
        self._n += 1
        self._sum_y += y * self.dt - self.friction[k] * lev * (x - self._x_prev)
        self._x_prev = x
        self._sum_g += g * self.dt
        self._sum_i0 += i0
        self._sum_i1 += i1
        if self._n * self.dt < self.min_time:
            return self.mass
        d_omega = omega - self._omega0
        num = self._sum_y - self._sum_i0 / self._n * d_omega
        den = self._sum_g - self._sum_i1 / self._n * d_omega
        if abs(den) < 1.0 * self._n * self.dt:   # the load hardly loads this joint: no information
            return self.mass
        self.mass = float(np.clip(-num / den, 0.0, self.max_mass))
        self.settled = True
        return self.mass
