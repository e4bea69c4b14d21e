"""Kinematics from cylinder strokes to boom angles and accelerometer readings (seed 6.4.4, Fig. 63).

The same machine description and the same chain functions as the plant: the stroke -> angle map is a
lookup table (seed 4.10's spirit) built once from the cylinder pins, and the accelerometer reading
is the specific force at its point in the link frame, from the joint angles, rates and accelerations.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from hydrodamp_common.machine import (
    Machine,
    angle_for_length,
    cylinder_lever,
    section_geometry,
)
from hydrodamp_common.planar_chain import (
    chain_arrays,
    pivots,
    point_kinematics,
    point_on_link,
)


class StrokeAngleMap:
    """Joint angle q (rad, the chain's, not the published one) and moment arm from stroke, per section."""

    def __init__(self, machine: Machine, points: int = 2001):
        self.x, self.q, self.lever = [], [], []
        for s in machine.sections:
            g = section_geometry(s)
            xs = np.linspace(0.0, g.stroke, points)
            qs = np.array([angle_for_length(s.cylinder, g.retracted_length + x) for x in xs])
            shift = 2 * math.pi * round((g.q_min - qs[0]) / (2 * math.pi))
            qs += shift                                    # the branch of the published angles
            self.x.append(xs)
            self.q.append(qs.tolist())
            self.lever.append([cylinder_lever(s.cylinder, q) for q in qs])
        self.offsets = np.array([s.joint.angle_offset for s in machine.sections])
        # the same tables as arrays, for the compiled all-sections lookup of every estimator step
        self._q_tab = np.array(self.q)
        self._l_tab = np.array(self.lever)
        self._dx = np.array([xs[1] - xs[0] for xs in self.x])
        self._x_max = np.array([xs[-1] for xs in self.x])

    def evaluate(self, strokes: np.ndarray, q_out: np.ndarray, lever_out: np.ndarray) -> None:
        """Angles and moment arms of all sections at once (what angle() and moment_arm() give)."""
        _tables_lookup(np.asarray(strokes, float), self._dx, self._x_max, self._q_tab, self._l_tab, q_out, lever_out)

    def _lookup(self, table: list, k: int, stroke: float) -> float:
        # uniform grid: index arithmetic instead of np.interp's search (called ~12 times a step)
        xs = self.x[k]
        u = min(max(stroke, 0.0), xs[-1]) / (xs[1] - xs[0])
        i = min(int(u), len(xs) - 2)
        f = u - i
        return float(table[i] + f * (table[i + 1] - table[i]))

    def angle(self, k: int, stroke: float) -> float:
        return self._lookup(self.q[k], k, stroke)

    def moment_arm(self, k: int, stroke: float) -> float:
        return self._lookup(self.lever[k], k, stroke)


@njit(cache=True)
def _tables_lookup(strokes, dx, x_max, q_tab, l_tab, q_out, l_out):
    n_pts = q_tab.shape[1]
    for k in range(strokes.shape[0]):
        u = min(max(strokes[k], 0.0), x_max[k]) / dx[k]
        i = min(int(u), n_pts - 2)
        f = u - i
        q_out[k] = q_tab[k, i] + f * (q_tab[k, i + 1] - q_tab[k, i])
        l_out[k] = l_tab[k, i] + f * (l_tab[k, i + 1] - l_tab[k, i])


class AccelerometerModel:
    """What an accelerometer at (along, across) on a link reads: [f_along, f_across, omega]."""

    def __init__(self, machine: Machine):
        self.links, self.base = chain_arrays(machine)
        self.g = machine.gravity

    def read(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, link: int, along: float,
             across: float) -> tuple[float, float, float]:
        return specific_force(np.asarray(q, float), np.asarray(qd, float), np.asarray(qdd, float),
                              self.links, self.base, self.g, link, along, across)


@njit(cache=True)
def specific_force(q, qd, qdd, links, base, gravity, link, along, across):
    """Specific force in the link frame and the link's rate, from the plant's chain functions."""
    pv, th = pivots(q, links, base)
    px, py = point_on_link(pv, th, link, along, across)
    jac, ax, ay = point_kinematics(q, qd, pv, th, link, px, py)
    w = 0.0
    for k in range(link + 1):
        ax += jac[0, k] * qdd[k]
        ay += jac[1, k] * qdd[k]
        w += qd[k]
    fx, fy = ax, ay + gravity
    c, s = math.cos(th[link]), math.sin(th[link])
    return c * fx + s * fy, -s * fx + c * fy, w
