"""Lumped-parameter model of a valve-controlled hydraulic boom: N sections on a planar chain.

Per section (seed Fig. 32, 37; 6.1.1): pilot stage H_p(s) (6.3) -> main spool 2nd-order lag (6.20,
15 Hz / 0.85 reduced form of 7.5.1) -> metering areas (6.11, 7.5.1) of the open-centre 6-port valve
-> workport volumes p_WR, p_WL (hose) -> counterbalance valves (6.18-6.19) or plain line ->
cylinder chambers p_CR, p_CL with pressure build-up (3.4-3.7) and beta(p) (6.39) -> cylinder force
(6.15) with viscous friction, piston leakage and end stops -> planar chain (6.1.2).
Shared: constant-flow supply node p_P with relief (6.12), open-centre gallery to tank.

The state is one flat float64 vector so that one compiled RK4 loop advances everything. Parameters
are packed from the validated :class:`~hydrodamp_common.machine.Machine` into two arrays, indexed by
the named constants below (numba reads module-level ints as compile-time constants).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from hydrodamp_common.counterbalance_valve import opening_target
from hydrodamp_common.fluid import bulk_modulus
from hydrodamp_common.machine import Machine, piston_areas, section_geometry, wrap_into
from hydrodamp_common.orifice import check_valve_flow, orifice_flow, relief_flow
from hydrodamp_common.planar_chain import (
    joint_accelerations_into,
    pivots,
    point_kinematics,
    point_on_link,
    potential_energy,
)
from hydrodamp_common.valve_characteristic import edge_area, open_centre_area

# --- state layout, per section ------------------------------------------------------------------
Q, QD, PILOT, PILOT_D, SPOOL, SPOOL_D, P_WR, P_WL, P_CR, P_CL, CBV_R, CBV_L, S_WR, S_WL = range(14)
NS = 14
# --- global states after the sections -------------------------------------------------------------
G_PP, G_SP, G_ENERGY = range(3)
NG = 3

# --- global parameters ------------------------------------------------------------------------
(RHO, BETA0, KBETA, PVAP, CD, DPTR, QPUMP, PRV, KRV, VP, PT, GRAV, MLOAD, BASE_X, BASE_Y,
 TAU_SENS, CHECK_BAND, LS, LS_MARGIN, LS_STANDBY, LS_TAU) = range(21)
NGP = 21
# --- per-section parameters; the first five columns are planar_chain's link row -----------------
(L_LEN, L_MASS, L_CX, L_CY, L_INERTIA,
 C_AX, C_AY, C_BX, C_BY, C_LMIN, C_STROKE, C_AR, C_AL, C_VDR, C_VDL, C_VISC, C_LEAK, C_KSTOP, C_CSTOP,
 V_WP, V_ZP, V_WS, V_ZS,
 E1_A, E1_S, E1_E, E1_C1, E1_C2, E1_C3, E1_C4,      # supply -> workport
 E2_A, E2_S, E2_E, E2_C1, E2_C2, E2_C3, E2_C4,      # workport -> tank
 E3_A, E3_S, E3_E, E3_C1, E3_C2, E3_C3, E3_C4,      # open centre P -> T
 V_WLEAK, V_ACA, V_ACC, V_PRP, V_PRK,
 LN_VR, LN_VL, LN_AR, LN_AL,
 B_HAS, B_PS, B_AP, B_AIN, B_AOUT, B_FULL, B_AMAX, B_TAU, B_CHKA, B_CHKC) = range(63)
NSP = 63

# Check valves open fully over this pressure band above cracking: a steep but continuous opening
# keeps the RK4 step free of chattering without changing the valve's steady flow.
CHECK_BAND_PA = 0.5e5


def pack(machine: Machine) -> tuple[np.ndarray, np.ndarray]:
    """(global params, section params N x NSP) in SI from a validated machine description."""
    f, sup = machine.fluid, machine.supply
    g = np.zeros(NGP)
    g[RHO], g[BETA0], g[KBETA], g[PVAP] = f.density, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure
    g[CD], g[DPTR] = f.discharge_coefficient, f.laminar_transition
    g[QPUMP], g[PRV], g[KRV], g[VP], g[PT] = sup.flow, sup.relief_pressure, sup.relief_gain, sup.volume, sup.tank_pressure
    g[GRAV], g[MLOAD] = machine.gravity, machine.load.mass
    g[BASE_X], g[BASE_Y] = machine.stand_pivot
    g[TAU_SENS] = machine.sensors.pressure.time_constant
    g[CHECK_BAND] = CHECK_BAND_PA
    if sup.kind == "load_sensing":
        g[LS], g[LS_MARGIN], g[LS_STANDBY], g[LS_TAU] = 1.0, sup.margin, sup.standby_pressure, sup.response_time
    sp = np.zeros((len(machine.sections), NSP))
    for k, s in enumerate(machine.sections):
        r = sp[k]
        lk, c, v = s.link, s.cylinder, s.valve
        r[L_LEN], r[L_MASS], r[L_CX], r[L_CY], r[L_INERTIA] = lk.length, lk.mass, lk.com[0], lk.com[1], lk.inertia
        a_r, a_l = piston_areas(c)
        r[C_AX], r[C_AY], r[C_BX], r[C_BY] = c.base[0], c.base[1], c.rod_end[0], c.rod_end[1]
        r[C_LMIN], r[C_STROKE], r[C_AR], r[C_AL] = c.retracted_length, c.stroke, a_r, a_l
        r[C_VDR], r[C_VDL], r[C_VISC], r[C_LEAK] = c.dead_volume_bore, c.dead_volume_rod, c.viscous_friction, c.leakage
        r[C_KSTOP], r[C_CSTOP] = c.end_stop_stiffness, c.end_stop_damping
        r[V_WP], r[V_ZP], r[V_WS], r[V_ZS] = v.pilot_frequency, v.pilot_damping, 2 * math.pi * v.spool_frequency, v.spool_damping
        for base_i, e in ((E1_A, v.supply_to_workport), (E2_A, v.workport_to_tank), (E3_A, v.open_centre)):
            if e is not None:      # a closed-centre valve has no open-centre edge: its row stays 0 (area 0)
                r[base_i:base_i + 7] = [e.max_area, e.start, e.end, *e.shape]
        r[V_WLEAK], r[V_ACA], r[V_ACC] = v.workport_leakage, v.anti_cavitation_area, v.anti_cavitation_cracking
        r[V_PRP], r[V_PRK] = v.port_relief_pressure, v.port_relief_gain
        r[LN_VR], r[LN_VL], r[LN_AR], r[LN_AL] = s.line_raise.volume, s.line_lower.volume, s.line_raise.area, s.line_lower.area
        cb = s.counterbalance
        if cb is not None:
            r[B_HAS] = 1.0
            r[B_PS], r[B_AP], r[B_AIN], r[B_AOUT] = cb.spring_setting, cb.pilot_ratio, cb.inlet_area_ratio, cb.outlet_area_ratio
            r[B_FULL], r[B_AMAX], r[B_TAU] = cb.full_open_overpressure, cb.max_area, cb.time_constant
            r[B_CHKA], r[B_CHKC] = cb.check_area, cb.check_cracking
    return g, sp


def state_size(n_sections: int) -> int:
    return n_sections * NS + NG


@njit(cache=True)
def cylinder_length_lever(q: float, ax: float, ay: float, bx: float, by: float) -> tuple:
    """Pin distance L(q) = |R(q) b - a| and its derivative dL/dq (the moment arm)."""
    cq, sq = math.cos(q), math.sin(q)
    px, py = cq * bx - sq * by, sq * bx + cq * by
    dx, dy = px - ax, py - ay
    length = math.sqrt(dx * dx + dy * dy)
    return length, (-py * dx + px * dy) / length


@njit(cache=True)
def _edge(r, i0, y_abs):
    return edge_area(y_abs, r[i0], r[i0 + 1], r[i0 + 2], r[i0 + 3], r[i0 + 4], r[i0 + 5], r[i0 + 6])


@njit(cache=True)
def make_work(n: int):
    """Work arrays of rhs() for n sections: tau, pivots, link rates, mass matrix, joint accelerations."""
    return np.empty(n), np.empty((n + 1, 2)), np.empty(n), np.empty((n, n)), np.empty(n)


@njit(cache=True)
def rhs(x: np.ndarray, u: np.ndarray, g: np.ndarray, sp: np.ndarray, dx: np.ndarray,
        force: np.ndarray, work) -> None:
    """dx/dt for state x under normalised valve currents u; ``force`` receives cylinder forces.

    ``work`` comes from make_work(): rhs allocates nothing, it runs ~10^6 times per episode.
    """
    n = sp.shape[0]
    tau, w_pv, w_thd, w_mm, qdd = work
    rho, cd, dptr = g[RHO], g[CD], g[DPTR]
    b0, kb, pvap, pt = g[BETA0], g[KBETA], g[PVAP], g[PT]
    band = g[CHECK_BAND]
    o = n * NS
    pp = x[o + G_PP]
    q = x[Q:n * NS:NS]    # views, no copies: the chain reads link rows straight from sp
    qd = x[QD:n * NS:NS]
    load_sensing = g[LS] > 0.5
    q_supply_out = 0.0
    inv_a2 = 0.0
    centre_closed = False
    p_ls = g[LS_STANDBY] - g[LS_MARGIN]      # the load-sensing signal: the highest fed workport
    for k in range(n):
        r = sp[k]
        j = k * NS
        y = x[j + SPOOL]
        if y != 0.0 and _edge(r, E1_A, min(abs(y), 1.0)) > 0.0:
            p_ls = max(p_ls, x[j + P_WR] if y > 0.0 else x[j + P_WL])
    # post-compensated sections see at most the margin across their metering edge (the compensator
    # throttles the rest); with the pump behind its target they see what it gives
    dp_comp = g[LS_MARGIN]
    q_demand = 0.0
    if load_sensing:
        for k in range(n):
            r = sp[k]
            j = k * NS
            y = x[j + SPOOL]
            a = _edge(r, E1_A, min(abs(y), 1.0))
            if a > 0.0:
                pw = x[j + P_WR] if y > 0.0 else x[j + P_WL]
                q_demand += orifice_flow(a, min(pp - pw, dp_comp), cd, rho, dptr)
    # flow sharing: beyond the pump's largest flow every compensated section gets the same share
    share = 1.0 if q_demand <= g[QPUMP] or q_demand <= 0.0 else g[QPUMP] / q_demand
    for k in range(n):
        r = sp[k]
        j = k * NS

        # pilot stage (6.1-6.3) and main spool, normalised to +/-1
        uk = min(1.0, max(-1.0, u[k]))
        wp, zp, ws, zs = r[V_WP], r[V_ZP], r[V_WS], r[V_ZS]
        dx[j + PILOT] = x[j + PILOT_D]
        dx[j + PILOT_D] = wp * wp * (uk - x[j + PILOT]) - 2.0 * zp * wp * x[j + PILOT_D]
        dx[j + SPOOL] = x[j + SPOOL_D]
        dx[j + SPOOL_D] = ws * ws * (x[j + PILOT] - x[j + SPOOL]) - 2.0 * zs * ws * x[j + SPOOL_D]
        y = x[j + SPOOL]
        ya = min(abs(y), 1.0)
        a_pw = _edge(r, E1_A, ya)
        a_wt = _edge(r, E2_A, ya)
        a_pt = open_centre_area(ya, r[E3_A], r[E3_S], r[E3_E], r[E3_C1], r[E3_C2], r[E3_C3], r[E3_C4])
        if a_pt <= 1e-12:
            centre_closed = True
        else:
            inv_a2 += 1.0 / (a_pt * a_pt)
        if y >= 0.0:
            a_pr, a_lt, a_pl, a_rt = a_pw, a_wt, 0.0, 0.0
        else:
            a_pr, a_lt, a_pl, a_rt = 0.0, 0.0, a_pw, a_wt

        pwr, pwl, pcr, pcl = x[j + P_WR], x[j + P_WL], x[j + P_CR], x[j + P_CL]
        if load_sensing:
            q_pr = share * orifice_flow(a_pr, min(pp - pwr, dp_comp), cd, rho, dptr)
            q_pl = share * orifice_flow(a_pl, min(pp - pwl, dp_comp), cd, rho, dptr)
        else:
            q_pr = orifice_flow(a_pr, pp - pwr, cd, rho, dptr)
            q_pl = orifice_flow(a_pl, pp - pwl, cd, rho, dptr)
        q_rt = orifice_flow(a_rt, pwr - pt, cd, rho, dptr)
        q_lt = orifice_flow(a_lt, pwl - pt, cd, rho, dptr)
        q_supply_out += q_pr + q_pl
        # anti-cavitation checks from tank, port reliefs and spool leakage to tank
        q_wr = (q_pr - q_rt
                + check_valve_flow(r[V_ACA], pt - pwr, r[V_ACC], band, cd, rho, dptr)
                - relief_flow(r[V_PRK], pwr, r[V_PRP]) - r[V_WLEAK] * (pwr - pt))
        q_wl = (q_pl - q_lt
                + check_valve_flow(r[V_ACA], pt - pwl, r[V_ACC], band, cd, rho, dptr)
                - relief_flow(r[V_PRK], pwl, r[V_PRP]) - r[V_WLEAK] * (pwl - pt))

        # line and counterbalance valves: net flow from workport volume into each chamber
        if r[B_HAS] > 0.5:
            tgt_r = opening_target(pcr, pwl, pwr, r[B_PS], r[B_AP], r[B_AIN], r[B_AOUT], r[B_FULL])
            tgt_l = opening_target(pcl, pwr, pwl, r[B_PS], r[B_AP], r[B_AIN], r[B_AOUT], r[B_FULL])
            dx[j + CBV_R] = (tgt_r - x[j + CBV_R]) / r[B_TAU]
            dx[j + CBV_L] = (tgt_l - x[j + CBV_L]) / r[B_TAU]
            q_to_cr = (check_valve_flow(r[B_CHKA], pwr - pcr, r[B_CHKC], band, cd, rho, dptr)
                       - orifice_flow(r[B_AMAX] * max(x[j + CBV_R], 0.0), pcr - pwr, cd, rho, dptr))
            q_to_cl = (check_valve_flow(r[B_CHKA], pwl - pcl, r[B_CHKC], band, cd, rho, dptr)
                       - orifice_flow(r[B_AMAX] * max(x[j + CBV_L], 0.0), pcl - pwl, cd, rho, dptr))
        else:
            dx[j + CBV_R] = 0.0
            dx[j + CBV_L] = 0.0
            q_to_cr = orifice_flow(r[LN_AR], pwr - pcr, cd, rho, dptr)
            q_to_cl = orifice_flow(r[LN_AL], pwl - pcl, cd, rho, dptr)

        # cylinder: stroke and rate from the joint, chambers, force (6.15)
        length, lever = cylinder_length_lever(q[k], r[C_AX], r[C_AY], r[C_BX], r[C_BY])
        xs = length - r[C_LMIN]
        xsd = lever * qd[k]
        stroke = r[C_STROKE]
        xc = min(max(xs, 0.0), stroke)
        v_r = r[C_VDR] + r[C_AR] * xc
        v_l = r[C_VDL] + r[C_AL] * (stroke - xc)
        q_leak = r[C_LEAK] * (pcr - pcl)
        dx[j + P_WR] = bulk_modulus(pwr, b0, kb, pvap) / r[LN_VR] * (q_wr - q_to_cr)
        dx[j + P_WL] = bulk_modulus(pwl, b0, kb, pvap) / r[LN_VL] * (q_wl - q_to_cl)
        dx[j + P_CR] = bulk_modulus(pcr, b0, kb, pvap) / v_r * (q_to_cr - r[C_AR] * xsd - q_leak)
        dx[j + P_CL] = bulk_modulus(pcl, b0, kb, pvap) / v_l * (q_to_cl + r[C_AL] * xsd + q_leak)
        f_stop = 0.0
        if xs < 0.0:
            f_stop = max(0.0, -r[C_KSTOP] * xs - r[C_CSTOP] * xsd)
        elif xs > stroke:
            f_stop = min(0.0, -r[C_KSTOP] * (xs - stroke) - r[C_CSTOP] * xsd)
        f = pcr * r[C_AR] - pcl * r[C_AL] - r[C_VISC] * xsd + f_stop
        force[k] = f
        tau[k] = f * lever
        # pressure sensors' response lag
        dx[j + S_WR] = (pwr - x[j + S_WR]) / g[TAU_SENS]
        dx[j + S_WL] = (pwl - x[j + S_WL]) / g[TAU_SENS]

    if load_sensing:
        # the pump's regulator drives p_P to the highest fed workport plus the margin, between the
        # standby pressure and the cut-off; it delivers what the sections take
        target = min(max(p_ls + g[LS_MARGIN], g[LS_STANDBY]), g[PRV])
        dx[o + G_PP] = (target - pp) / g[LS_TAU]
        dx[o + G_ENERGY] = pp * q_supply_out
    else:
        # supply node: constant flow in, valve sections and the open-centre gallery out
        a_centre = 0.0 if centre_closed else 1.0 / math.sqrt(inv_a2)  # orifices in series
        q_pt = orifice_flow(a_centre, pp - pt, cd, rho, dptr)
        q_rv = relief_flow(g[KRV], pp, g[PRV])
        dx[o + G_PP] = bulk_modulus(pp, b0, kb, pvap) / g[VP] * (g[QPUMP] - q_supply_out - q_pt - q_rv)
        dx[o + G_ENERGY] = pp * g[QPUMP]
    dx[o + G_SP] = (pp - x[o + G_SP]) / g[TAU_SENS]

    joint_accelerations_into(q, qd, tau, sp, g[BASE_X], g[BASE_Y], g[MLOAD], g[GRAV], w_pv, w_thd, w_mm, qdd)
    for k in range(n):
        dx[k * NS + Q] = qd[k]
        dx[k * NS + QD] = qdd[k]


@njit(cache=True)
def advance(x: np.ndarray, u: np.ndarray, g: np.ndarray, sp: np.ndarray, dt: float, steps: int) -> None:
    """Classic fixed-step RK4 over ``steps`` steps of ``dt`` with the valve currents held (in place)."""
    m = x.shape[0]
    n = sp.shape[0]
    k1 = np.empty(m)
    k2 = np.empty(m)
    k3 = np.empty(m)
    k4 = np.empty(m)
    xt = np.empty(m)
    force = np.empty(n)
    work = make_work(n)
    for _ in range(steps):
        rhs(x, u, g, sp, k1, force, work)
        for i in range(m):
            xt[i] = x[i] + 0.5 * dt * k1[i]
        rhs(xt, u, g, sp, k2, force, work)
        for i in range(m):
            xt[i] = x[i] + 0.5 * dt * k2[i]
        rhs(xt, u, g, sp, k3, force, work)
        for i in range(m):
            xt[i] = x[i] + dt * k3[i]
        rhs(xt, u, g, sp, k4, force, work)
        for i in range(m):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


# --- truth outputs --------------------------------------------------------------------------------
# per section: q, qd, qdd, stroke, stroke rate, p_WR, p_WL, p_CR, p_CL, cylinder force, joint torque
O_Q, O_QD, O_QDD, O_X, O_XD, O_PWR, O_PWL, O_PCR, O_PCL, O_F, O_TAU = range(11)
NO = 11


@njit(cache=True)
def outputs(x: np.ndarray, u: np.ndarray, g: np.ndarray, sp: np.ndarray, acc: np.ndarray,
            sec_out: np.ndarray, acc_out: np.ndarray) -> None:
    """Noise-free truth: per-section table (N x NO) and accelerometers' specific force.

    ``acc`` rows are [link index, along, across]; ``acc_out`` rows get [f_along, f_across, omega]
    in the link frame (an accelerometer at rest reads +g upwards).
    """
    n = sp.shape[0]
    dx = np.empty(x.shape[0])
    force = np.empty(n)
    rhs(x, u, g, sp, dx, force, make_work(n))
    q = x[Q:n * NS:NS]
    qd = x[QD:n * NS:NS]
    for k in range(n):
        r = sp[k]
        j = k * NS
        length, lever = cylinder_length_lever(q[k], r[C_AX], r[C_AY], r[C_BX], r[C_BY])
        sec_out[k, O_Q], sec_out[k, O_QD], sec_out[k, O_QDD] = q[k], qd[k], dx[j + QD]
        sec_out[k, O_X], sec_out[k, O_XD] = length - r[C_LMIN], lever * qd[k]
        sec_out[k, O_PWR], sec_out[k, O_PWL] = x[j + P_WR], x[j + P_WL]
        sec_out[k, O_PCR], sec_out[k, O_PCL], sec_out[k, O_F] = x[j + P_CR], x[j + P_CL], force[k]
        sec_out[k, O_TAU] = force[k] * lever
    base = np.array((g[BASE_X], g[BASE_Y]))
    pv, th = pivots(q, sp, base)
    for a in range(acc.shape[0]):
        i = int(acc[a, 0])
        px, py = point_on_link(pv, th, i, acc[a, 1], acc[a, 2])
        jac, ax, ay = point_kinematics(q, qd, pv, th, i, px, py)
        om = 0.0
        for k in range(i + 1):
            ax += jac[0, k] * dx[k * NS + QD]
            ay += jac[1, k] * dx[k * NS + QD]
            om += qd[k]
        fx, fy = ax, ay + g[GRAV]
        c, s = math.cos(th[i]), math.sin(th[i])
        acc_out[a, 0] = c * fx + s * fy
        acc_out[a, 1] = -s * fx + c * fy
        acc_out[a, 2] = om


def initial_state(machine: Machine, joint_angles: dict[str, float] | None = None) -> np.ndarray:
    """State at rest at the configured (or given, published-angle radians) joint angles.

    Chamber pressures are set to hold the boom statically (gravity torque / moment arm), shared
    between the chambers as a real held cylinder would be after settling: the rod side at tank
    pressure plus a small residual, the bore side carrying the load. The workport volumes start at
    tank pressure behind closed counterbalance valves, at their chamber's pressure where the hose
    connects them straight (no counterbalance valve); the supply at the open-centre pressure. Anything not exactly in equilibrium settles in the first tenth of a second.
    """
    g, sp = pack(machine)
    n = len(machine.sections)
    x = np.zeros(state_size(n))
    q = np.zeros(n)
    for k, s in enumerate(machine.sections):
        ang = s.joint.initial if joint_angles is None or s.name not in joint_angles else joint_angles[s.name]
        q[k] = ang - s.joint.angle_offset
        geo = section_geometry(s)
        q[k] = wrap_into(q[k], geo.q_min, geo.q_max)
    links = sp
    base = np.array(machine.stand_pivot)
    h = 1e-6
    pt = machine.supply.tank_pressure
    residual = 2e5
    for k, s in enumerate(machine.sections):
        qp, qm = q.copy(), q.copy()
        qp[k] += h
        qm[k] -= h
        tau_g = -(potential_energy(qp, links, base, machine.load.mass, machine.gravity)
                  - potential_energy(qm, links, base, machine.load.mass, machine.gravity)) / (2 * h)
        _, lever = cylinder_length_lever(q[k], *s.cylinder.base, *s.cylinder.rod_end)
        a_r, a_l = piston_areas(s.cylinder)
        f_needed = -tau_g / lever
        pcl = pt + residual
        pcr = (f_needed + pcl * a_l) / a_r
        j = k * NS
        x[j + Q] = q[k]
        x[j + P_CR], x[j + P_CL] = pcr, pcl
        if s.counterbalance is None:      # the hoses connect workports and chambers: one pressure each side
            x[j + P_WR] = x[j + S_WR] = pcr
            x[j + P_WL] = x[j + S_WL] = pcl
        else:                             # the counterbalance valves shut the chambers in
            x[j + P_WR] = x[j + P_WL] = pt
            x[j + S_WR] = x[j + S_WL] = pt
    p_idle = machine.supply.standby_pressure if machine.supply.kind == "load_sensing" else pt + 5e5
    x[n * NS + G_PP] = x[n * NS + G_SP] = p_idle
    return x
