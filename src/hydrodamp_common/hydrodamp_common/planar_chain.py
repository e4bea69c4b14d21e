"""Planar serial chain of rigid links on revolute joints (seed 6.1.2: rigid bodies, pivots, gravity).

Joint k turns link k relative to link k-1 (link -1 is the stand); theta_k = q_0 + ... + q_k is the
absolute angle of link k. For a point P on link i the Jacobian column of joint k <= i is
z x (P - pivot_k); its acceleration at zero joint acceleration (the velocity-product term) is
-sum_j thetadot_j^2 (segment of link j towards P). The equations of motion are then

    M(q) qdd = tau + sum_b m_b J_b^T (g - a_vp,b),   M = sum_b m_b J_b^T J_b + I_b J_w,b^T J_w,b

which is Newton-Euler projected on the joints (the same result as Lagrange's equations, without
Christoffel symbols). ``links`` rows are [length, mass, com_along, com_across, inertia_about_com].
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

LENGTH, MASS, COM_X, COM_Y, INERTIA = 0, 1, 2, 3, 4


def chain_arrays(machine) -> tuple[np.ndarray, np.ndarray]:
    """(link rows N x 5 [length, mass, com_along, com_across, inertia], stand pivot [x, y]) of a
    machine description (:class:`hydrodamp_common.machine.Machine`), in SI."""
    rows = np.array([[s.link.length, s.link.mass, s.link.com[0], s.link.com[1], s.link.inertia]
                     for s in machine.sections], float).reshape(-1, 5)
    return np.ascontiguousarray(rows), np.array(machine.stand_pivot, float)


@njit(cache=True)
def pivots(q: np.ndarray, links: np.ndarray, base: np.ndarray) -> tuple:
    """(pivot positions (N+1)x2 including the tip, absolute angles theta (N))."""
    n = q.shape[0]
    pv = np.empty((n + 1, 2))
    th = np.empty(n)
    pv[0, 0], pv[0, 1] = base[0], base[1]
    a = 0.0
    for i in range(n):
        a += q[i]
        th[i] = a
        pv[i + 1, 0] = pv[i, 0] + links[i, LENGTH] * math.cos(a)
        pv[i + 1, 1] = pv[i, 1] + links[i, LENGTH] * math.sin(a)
    return pv, th


@njit(cache=True)
def point_on_link(pv: np.ndarray, th: np.ndarray, i: int, along: float, across: float) -> tuple:
    c, s = math.cos(th[i]), math.sin(th[i])
    return pv[i, 0] + c * along - s * across, pv[i, 1] + s * along + c * across


@njit(cache=True)
def point_kinematics(q, qd, pv, th, i, px, py):
    """Jacobian (2xN) of point (px, py) on link i and its velocity-product acceleration (2)."""
    n = q.shape[0]
    jac = np.zeros((2, n))
    for k in range(i + 1):
        jac[0, k] = -(py - pv[k, 1])
        jac[1, k] = px - pv[k, 0]
    thd = 0.0
    ax, ay = 0.0, 0.0
    for j in range(i + 1):
        thd += qd[j]
        if j < i:
            ex, ey = pv[j + 1, 0] - pv[j, 0], pv[j + 1, 1] - pv[j, 1]
        else:
            ex, ey = px - pv[j, 0], py - pv[j, 1]
        ax -= thd * thd * ex
        ay -= thd * thd * ey
    return jac, ax, ay


@njit(cache=True)
def solve_in_place(m: np.ndarray, x: np.ndarray) -> None:
    """Gaussian elimination with partial pivoting for the few-by-few mass matrix; x becomes m^-1 x."""
    n = x.shape[0]
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(m[r, c]) > abs(m[p, c]):
                p = r
        if p != c:
            for k in range(n):
                m[c, k], m[p, k] = m[p, k], m[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, n):
            f = m[r, c] / m[c, c]
            for k in range(c, n):
                m[r, k] -= f * m[c, k]
            x[r] -= f * x[c]
    for c in range(n - 1, -1, -1):
        s = x[c]
        for k in range(c + 1, n):
            s -= m[c, k] * x[k]
        x[c] = s / m[c, c]


@njit(cache=True)
def joint_accelerations(q, qd, tau, links, base_x, base_y, tip_mass, gravity):
    """qdd from M(q) qdd = tau + gravity - velocity-product terms; ``tip_mass`` sits at the last tip."""
    n = q.shape[0]
    qdd = np.empty(n)
    joint_accelerations_into(q, qd, tau, links, base_x, base_y, tip_mass, gravity,
                             np.empty((n + 1, 2)), np.empty(n), np.empty((n, n)), qdd)
    return qdd


@njit(cache=True)
def joint_accelerations_into(q, qd, tau, links, base_x, base_y, tip_mass, gravity, pv, thd, mm, qdd):
    """joint_accelerations writing into caller-owned work arrays (pv (N+1)x2, thd N, mm NxN, qdd N).

    Jacobian columns are formed on the fly (z x (P - pivot_k)) and nothing is allocated: this runs
    four times per RK4 step, where small-array allocation used to cost more than the arithmetic.
    """
    n = q.shape[0]
    th = 0.0
    w = 0.0
    pv[0, 0], pv[0, 1] = base_x, base_y
    for i in range(n):
        th += q[i]
        w += qd[i]
        thd[i] = w
        pv[i + 1, 0] = pv[i, 0] + links[i, LENGTH] * math.cos(th)
        pv[i + 1, 1] = pv[i, 1] + links[i, LENGTH] * math.sin(th)
    mm[:, :] = 0.0
    qdd[:] = tau
    th = 0.0
    for b in range(n + 1):
        if b < n:
            i = b
            th += q[i]
            m = links[i, MASS]
            inertia = links[i, INERTIA]
            c, s = math.cos(th), math.sin(th)
            px = pv[i, 0] + c * links[i, COM_X] - s * links[i, COM_Y]
            py = pv[i, 1] + s * links[i, COM_X] + c * links[i, COM_Y]
        else:
            i = n - 1
            m = tip_mass
            inertia = 0.0
            px, py = pv[n, 0], pv[n, 1]
        if m == 0.0:
            continue
        # velocity-product acceleration of the point
        ax, ay = 0.0, 0.0
        for j in range(i + 1):
            ex = (pv[j + 1, 0] if j < i else px) - pv[j, 0]
            ey = (pv[j + 1, 1] if j < i else py) - pv[j, 1]
            ax -= thd[j] * thd[j] * ex
            ay -= thd[j] * thd[j] * ey
        for r in range(i + 1):
            jxr, jyr = -(py - pv[r, 1]), px - pv[r, 0]
            qdd[r] += m * (jxr * (-ax) + jyr * (-gravity - ay))
            for k in range(i + 1):
                jxk, jyk = -(py - pv[k, 1]), px - pv[k, 0]
                mm[r, k] += m * (jxr * jxk + jyr * jyk) + inertia
    solve_in_place(mm, qdd)


def potential_energy(q: np.ndarray, links: np.ndarray, base: np.ndarray, tip_mass: float,
                     gravity: float) -> float:
    """Gravitational potential sum m g y of links and tip load (for tests: tau_g = -dV/dq)."""
    pv, th = pivots(np.asarray(q, float), links, base)
    v = 0.0
    for i in range(len(q)):
        _, y = point_on_link(pv, th, i, links[i, COM_X], links[i, COM_Y])
        v += links[i, MASS] * gravity * y
    return v + tip_mass * gravity * pv[len(q), 1]


@njit(cache=True)
def gravity_torques(q: np.ndarray, links: np.ndarray, base_x: float, base_y: float, gravity: float) -> tuple:
    """(tau_g0, tau_g1): gravity torques of the chain alone and per kg of tip load, per joint.

    With g = (0, -g) and the Jacobian column z x (P - pivot_k), the torque of a mass m at P about
    joint k is -g m (P_x - pivot_k,x); the chain's gravity torque is linear in the tip load.
    """
    n = q.shape[0]
    pv = np.empty((n + 1, 2))
    pv[0, 0], pv[0, 1] = base_x, base_y
    cx = np.empty(n)
    th = 0.0
    for i in range(n):
        th += q[i]
        c, s = math.cos(th), math.sin(th)
        cx[i] = pv[i, 0] + c * links[i, COM_X] - s * links[i, COM_Y]
        pv[i + 1, 0] = pv[i, 0] + links[i, LENGTH] * c
        pv[i + 1, 1] = pv[i, 1] + links[i, LENGTH] * s
    t0 = np.zeros(n)
    t1 = np.zeros(n)
    for k in range(n):
        for i in range(k, n):
            t0[k] -= gravity * links[i, MASS] * (cx[i] - pv[k, 0])
        t1[k] = -gravity * (pv[n, 0] - pv[k, 0])
    return t0, t1


@njit(cache=True)
def mass_matrices(q: np.ndarray, links: np.ndarray, base_x: float, base_y: float) -> tuple:
    """(M_0, M_1): the joint-space mass matrix of the chain alone and per kg of tip load,
    M(q, M_L) = M_0 + M_L M_1 (the mass matrix of joint_accelerations, linear in the tip load)."""
    n = q.shape[0]
    pv = np.empty((n + 1, 2))
    pv[0, 0], pv[0, 1] = base_x, base_y
    cm = np.empty((n, 2))
    th = 0.0
    for i in range(n):
        th += q[i]
        c, s = math.cos(th), math.sin(th)
        cm[i, 0] = pv[i, 0] + c * links[i, COM_X] - s * links[i, COM_Y]
        cm[i, 1] = pv[i, 1] + s * links[i, COM_X] + c * links[i, COM_Y]
        pv[i + 1, 0] = pv[i, 0] + links[i, LENGTH] * c
        pv[i + 1, 1] = pv[i, 1] + links[i, LENGTH] * s
    m0 = np.zeros((n, n))
    m1 = np.zeros((n, n))
    for i in range(n):
        for r in range(i + 1):
            for k in range(i + 1):
                m0[r, k] += links[i, MASS] * ((cm[i, 1] - pv[r, 1]) * (cm[i, 1] - pv[k, 1])
                                              + (cm[i, 0] - pv[r, 0]) * (cm[i, 0] - pv[k, 0])) + links[i, INERTIA]
    for r in range(n):
        for k in range(n):
            m1[r, k] = (pv[n, 1] - pv[r, 1]) * (pv[n, 1] - pv[k, 1]) + (pv[n, 0] - pv[r, 0]) * (pv[n, 0] - pv[k, 0])
    return m0, m1
