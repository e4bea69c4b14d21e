"""Lumped-parameter wheel loader on a rough road (seed 9.1-9.3, Fig. 12, 73-79), and its simulator.

Mechanics (9.1, Fig. 79): generalised coordinates q = [z, alpha, beta_rel]: the tractor's heave
and pitch on its front and rear tyres (parallel spring-dampers that cannot pull, Fig. 12), and the
boom with bucket and load pinned on the tractor, turned by the lift cylinders. The vehicle drives
at constant speed v; the front tyre sees the road at x(t) = v t + x_f, the rear the same road
delayed by the wheelbase / v. Equations of motion from d'Alembert's principle over the bodies'
points, M(q) q'' = sum_i m_i J_i^T (g - a_vp,i) + Q_tyres + Q_cylinder, with J_i the Jacobian of a
point's position and a_vp,i its velocity-product acceleration (-theta'^2 R(theta) p per rotation).
The cylinder force is internal to tractor and boom, so it acts on beta_rel only, through dL/dbeta.

Hydraulics (9.2, Fig. 68): the load-sensing, post-compensated boom section (Eq. 7.1): spool as a
second-order lag of the current (its natural frequency and damping are the valve dynamics of
10.3.2), metered inflow c_d A(i_n) sqrt(2 margin / rho), orifice return; raise and rod chambers
with pressure build-up (3.4-3.7) and beta(p) (6.39); anti-cavitation checks; the passive ride
control circuit of :mod:`ride_control` on the raise chamber. The pump draws p_P Q_P with
p_P = p_LS + margin (the standby pressure with the valve closed): the hydraulic energy the active
method costs (seed 10.3.3).

Outputs: p_WR, p_WL (the chambers, through the sensors' lag), beta_rel, the vertical accelerations
of the cab and bucket points (z_cab'', z_bkt'', seed 9.3) without gravity.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
from numba import njit

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.fluid import bulk_modulus
from hydrodamp_common.orifice import check_valve_flow, orifice_flow, relief_flow
from hydrodamp_common.valve_characteristic import edge_area
from hydrodamp_common.wheel_loader import (
    WheelLoader,
    beta_range,
    boom_gravity_moment,
    cylinder_length_lever,
    piston_areas,
)

from .ride_control import accumulator_compliance, spool_areas, weighted_differential
from .road_profile import RoadProfile, generate, read_profile
from .sensors import Reading, SensorModel
from .truth import SectionTruth, Truth

# --- state ---------------------------------------------------------------------------------------
Z, AL, BE, ZD, ALD, BED, XV, XVD, PR, PL, PACC, P4, SR, SL, ENERGY = range(15)
NX = 15
# --- parameters ----------------------------------------------------------------------------------
(RHO, BETA0, KBETA, PVAP, CD, DPTR, GRAV, PT,
 MT, IT, FAX, FAZ, RAX, RAZ, PVX, PVZ,
 KF, CF, KR, CR, DF0, DR0,
 MB, IB, BCX, BCZ, MK, IK, BKX, BKZ,
 CAX, CAZ, CBX, CBZ, LMIN, STROKE, AR, ALA, VDR, VDL, CVISC, CLEAK, KSTOP, CSTOP,
 WV, ZV, E1A, E1S, E1E, E1C1, E1C2, E1C3, E1C4, E2A, E2S, E2E, E2C1, E2C2, E2C3, E2C4,
 MARGIN, PMAX, PSTBY, ACA, ACC,
 RC_ON, RC_EN, VACC, PPRE, GAMMA, DP2, DP4, RATIO, TAU, A9A, ART, ACHK, ADUMP, PRV, KPRV,
 SPEED, TAU_SENS, CHECK_BAND, ROAD_DX, ROAD_X0) = range(85)
NP = 85
LEAD_IN_M = 10.0   # the road's first metres ramp in: the drive starts at rest on level ground


def pack(m: WheelLoader) -> np.ndarray:
    """Parameter vector in SI from a validated description; the tyres' static deflections are set
    so that the configured initial state (z = 0, alpha = 0, beta_rel = initial) is the equilibrium."""
    p = np.zeros(NP)
    f = m.fluid
    p[RHO], p[BETA0], p[KBETA], p[PVAP] = f.density, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure
    p[CD], p[DPTR], p[GRAV], p[PT] = f.discharge_coefficient, f.laminar_transition, m.gravity, 0.0
    t = m.tractor
    p[MT], p[IT] = t.mass, t.pitch_inertia
    p[FAX], p[FAZ], p[RAX], p[RAZ] = *t.front_axle, *t.rear_axle
    p[PVX], p[PVZ] = t.boom_pivot
    p[KF], p[CF], p[KR], p[CR] = m.tyres.front.stiffness, m.tyres.front.damping, m.tyres.rear.stiffness, m.tyres.rear.damping
    lk, bk = m.boom.link, m.bucket
    p[MB], p[IB], p[BCX], p[BCZ] = lk.mass, lk.inertia, lk.com[0], lk.com[1]
    p[MK], p[IK], p[BKX], p[BKZ] = bk.mass + m.load.mass, bk.inertia, bk.position[0], bk.position[1]
    c = m.boom.cylinder
    a_r, a_l = piston_areas(c)
    p[CAX], p[CAZ], p[CBX], p[CBZ] = *c.base, *c.rod_end
    p[LMIN], p[STROKE], p[AR], p[ALA] = c.retracted_length, c.stroke, a_r, a_l
    p[VDR], p[VDL], p[CVISC], p[CLEAK] = c.dead_volume_bore, c.dead_volume_rod, c.viscous_friction, c.leakage
    p[KSTOP], p[CSTOP] = c.end_stop_stiffness, c.end_stop_damping
    v = m.boom.valve
    p[WV], p[ZV] = 2 * math.pi * v.spool_frequency, v.spool_damping
    for base_i, e in ((E1A, v.supply_to_workport), (E2A, v.workport_to_tank)):
        p[base_i:base_i + 7] = [e.max_area, e.start, e.end, *e.shape]
    p[MARGIN], p[PMAX], p[PSTBY], p[ACA], p[ACC] = v.margin, v.max_pressure, v.standby_pressure, v.anti_cavitation_area, v.anti_cavitation_cracking
    rc = m.ride_control
    p[RC_ON], p[RC_EN] = float(rc.installed), float(rc.installed and rc.enabled)
    p[VACC], p[PPRE], p[GAMMA], p[DP2], p[DP4] = rc.accumulator_volume, rc.precharge, rc.polytropic_exponent, rc.dp2, rc.dp4
    p[RATIO], p[TAU], p[A9A], p[ART], p[ACHK], p[ADUMP] = rc.area_ratio, rc.time_constant, rc.area_raise_accumulator, rc.area_rod_tank, rc.area_check, rc.area_dump
    p[PRV], p[KPRV] = rc.relief_pressure, rc.relief_gain
    p[SPEED] = m.drive.speed
    p[TAU_SENS] = m.sensors.pressure.time_constant
    p[CHECK_BAND] = 0.5e5
    # static tyre loads: sum F = W, sum F x_axle = sum m g x (moments about the centre of gravity)
    beta0 = m.boom.initial
    w, mx = 0.0, 0.0
    for mass, x in ((t.mass, 0.0), (p[MB], _world(p, 0.0, beta0, p[BCX], p[BCZ])[0]),
                    (p[MK], _world(p, 0.0, beta0, p[BKX], p[BKZ])[0])):
        w += mass * m.gravity
        mx += mass * m.gravity * x
    xf, xr = t.front_axle[0], t.rear_axle[0]
    f_front = (mx - w * xr) / (xf - xr)
    f_rear = w - f_front
    if f_front <= 0 or f_rear <= 0:
        raise ValueError(f"{m.name}: the machine tips over at rest (axle loads {f_front:.0f} N, {f_rear:.0f} N)")
    p[DF0], p[DR0] = f_front / p[KF], f_rear / p[KR]
    return p


def _world(p: np.ndarray, alpha: float, beta: float, bx: float, bz: float) -> tuple[float, float]:
    """Boom-frame point -> position relative to the tractor's centre of gravity (world axes)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    ph = alpha + beta - math.pi / 2
    cp, sp = math.cos(ph), math.sin(ph)
    return (ca * p[PVX] - sa * p[PVZ] + cp * bx - sp * bz, sa * p[PVX] + ca * p[PVZ] + sp * bx + cp * bz)


@njit(cache=True)
def _road(x: float, zr: np.ndarray, dx: float) -> tuple:
    """Road height and slope dz/dx at x on the grid zr (held at its ends)."""
    f = min(max(x / dx, 0.0), zr.size - 1.000001)
    i = int(f)
    w = f - i
    return zr[i] + w * (zr[i + 1] - zr[i]), (zr[i + 1] - zr[i]) / dx


@njit(cache=True)
def _cylinder(p: np.ndarray, beta: float) -> tuple:
    th = beta - math.pi / 2
    c, s = math.cos(th), math.sin(th)
    bx, bz = p[CBX], p[CBZ]
    dx = bx * c - bz * s - p[CAX]
    dz = bx * s + bz * c - p[CAZ]
    length = math.sqrt(dx * dx + dz * dz)
    lever = (dx * (-bx * s - bz * c) + dz * (bx * c - bz * s)) / length
    return length, lever


@njit(cache=True)
def _point(p, alpha, beta, ad, bd, on_boom, px, pz, J, avp):
    """Jacobian (2 x 3) and velocity-product acceleration of a point (tractor- or boom-fixed)."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    J[0, 0], J[1, 0] = 0.0, 1.0
    if not on_boom:
        J[0, 1], J[1, 1] = -sa * px - ca * pz, ca * px - sa * pz
        J[0, 2], J[1, 2] = 0.0, 0.0
        avp[0] = -ad * ad * (ca * px - sa * pz)
        avp[1] = -ad * ad * (sa * px + ca * pz)
        return
    ph = alpha + beta - math.pi / 2
    cp, sp = math.cos(ph), math.sin(ph)
    dbx, dbz = -sp * px - cp * pz, cp * px - sp * pz
    J[0, 1], J[1, 1] = -sa * p[PVX] - ca * p[PVZ] + dbx, ca * p[PVX] - sa * p[PVZ] + dbz
    J[0, 2], J[1, 2] = dbx, dbz
    phd = ad + bd
    avp[0] = -ad * ad * (ca * p[PVX] - sa * p[PVZ]) - phd * phd * (cp * px - sp * pz)
    avp[1] = -ad * ad * (sa * p[PVX] + ca * p[PVZ]) - phd * phd * (sp * px + cp * pz)


@njit(cache=True)
def _solve3(M: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """out = M^-1 f by Cramer's rule: the 3 x 3 mass matrix, without LAPACK's allocations per call."""
    a, b, c = M[0, 0], M[0, 1], M[0, 2]
    d, e, g = M[1, 0], M[1, 1], M[1, 2]
    h, i, k = M[2, 0], M[2, 1], M[2, 2]
    c0, c1, c2 = e * k - g * i, g * h - d * k, d * i - e * h
    det = a * c0 + b * c1 + c * c2
    out[0] = (f[0] * c0 + b * (g * f[2] - f[1] * k) + c * (f[1] * i - e * f[2])) / det
    out[1] = (a * (f[1] * k - g * f[2]) + f[0] * c1 + c * (d * f[2] - f[1] * h)) / det
    out[2] = (a * (e * f[2] - f[1] * i) + b * (f[1] * h - d * f[2]) + f[0] * c2) / det


@njit(cache=True)
def rhs(t: float, x: np.ndarray, u: float, p: np.ndarray, zr: np.ndarray, dx_out: np.ndarray,
        aux: np.ndarray, M: np.ndarray, J: np.ndarray, v3: np.ndarray) -> None:
    """dx/dt into dx_out; aux gets [q''(3), p_P, Q_P, F_front, F_rear, F_cyl, stroke, stroke rate,
    road height under the front and the rear axle]. M (3 x 3), J (2 x 3) and v3 (9) are scratch
    arrays the caller owns: this runs four times per 50 us step, and allocating them here (with
    LAPACK's solve) took two thirds of its time."""
    alpha, beta = x[AL], x[BE]
    zd, ad, bd = x[ZD], x[ALD], x[BED]
    M[:, :] = 0.0
    f = v3[0:3]
    f[:] = 0.0
    qdd = v3[3:6]
    avp = v3[6:8]
    g = p[GRAV]
    # tractor body: its centre of gravity and its pitch inertia
    M[0, 0] += p[MT]
    f[0] -= p[MT] * g
    M[1, 1] += p[IT]
    # boom and bucket (with the load): points on the boom, their inertias turn with alpha + beta
    for k in range(2):
        if k == 0:
            mass, inertia, bx, bz = p[MB], p[IB], p[BCX], p[BCZ]
        else:
            mass, inertia, bx, bz = p[MK], p[IK], p[BKX], p[BKZ]
        _point(p, alpha, beta, ad, bd, True, bx, bz, J, avp)
        for i in range(3):
            f[i] += mass * (J[0, i] * (-avp[0]) + J[1, i] * (-g - avp[1]))
            for j in range(3):
                M[i, j] += mass * (J[0, i] * J[0, j] + J[1, i] * J[1, j])
        M[1, 1] += inertia
        M[1, 2] += inertia
        M[2, 1] += inertia
        M[2, 2] += inertia
    # tyres: vertical forces at the axles, no tension (the tyre lifts off)
    v = p[SPEED]
    ca, sa = math.cos(alpha), math.sin(alpha)
    for k in range(2):
        if k == 0:
            ax, az, kt, ct, d0 = p[FAX], p[FAZ], p[KF], p[CF], p[DF0]
        else:
            ax, az, kt, ct, d0 = p[RAX], p[RAZ], p[KR], p[CR], p[DR0]
        zr_h, slope = _road(v * t + ax + p[ROAD_X0], zr, p[ROAD_DX])
        h = x[Z] + sa * ax + ca * az - az               # axle height change from rest
        dh_da = ca * ax - sa * az
        hd = zd + dh_da * ad
        force = kt * (d0 + zr_h - h) + ct * (slope * v - hd)
        if force < 0.0:
            force = 0.0
        aux[5 + k] = force
        aux[10 + k] = zr_h
        f[0] += force
        f[1] += force * dh_da
    # lift cylinders
    length, lever = _cylinder(p, beta)
    s = length - p[LMIN]
    sd = lever * bd
    a_r, a_l = p[AR], p[ALA]
    f_stop = 0.0
    if s < 0.0:
        f_stop = -p[KSTOP] * s - p[CSTOP] * sd
    elif s > p[STROKE]:
        f_stop = -p[KSTOP] * (s - p[STROKE]) - p[CSTOP] * sd
    f_cyl = x[PR] * a_r - x[PL] * a_l - p[CVISC] * sd + f_stop
    f[2] += f_cyl * lever
    _solve3(M, f, qdd)                               # M q'' = f
    dx_out[Z], dx_out[AL], dx_out[BE] = zd, ad, bd
    dx_out[ZD], dx_out[ALD], dx_out[BED] = qdd[0], qdd[1], qdd[2]
    # directional valve: spool lag of the current
    wv, zv = p[WV], p[ZV]
    dx_out[XV] = x[XVD]
    dx_out[XVD] = wv * wv * (u - x[XV]) - 2.0 * zv * wv * x[XVD]
    y = x[XV]
    ya = min(abs(y), 1.0)
    a_in = edge_area(ya, p[E1A], p[E1S], p[E1E], p[E1C1], p[E1C2], p[E1C3], p[E1C4])
    a_out = edge_area(ya, p[E2A], p[E2S], p[E2E], p[E2C1], p[E2C2], p[E2C3], p[E2C4])
    rho, cd, dtr, pt = p[RHO], p[CD], p[DPTR], p[PT]
    pr, pl = x[PR], x[PL]
    q_pr = q_pl = q_rt = q_lt = 0.0
    p_load = 0.0
    if y > 0.0:
        p_load = pr
        dp = min(p[MARGIN], max(p[PMAX] - pr, 0.0))
        q_pr = orifice_flow(a_in, dp, cd, rho, dtr)
        q_lt = orifice_flow(a_out, pl - pt, cd, rho, dtr)
    elif y < 0.0:
        p_load = pl
        dp = min(p[MARGIN], max(p[PMAX] - pl, 0.0))
        q_pl = orifice_flow(a_in, dp, cd, rho, dtr)
        q_rt = orifice_flow(a_out, pr - pt, cd, rho, dtr)
    q_pump = q_pr + q_pl
    p_pump = p[PSTBY] if q_pump <= 0.0 else min(max(p_load + p[MARGIN], p[PSTBY]), p[PMAX])
    q_acr = check_valve_flow(p[ACA], pt - pr, p[ACC], p[CHECK_BAND], cd, rho, dtr)
    q_acl = check_valve_flow(p[ACA], pt - pl, p[ACC], p[CHECK_BAND], cd, rho, dtr)
    # passive ride control on the raise chamber
    q_ra = q_lrc = 0.0
    if p[RC_ON] > 0.0:
        pa, p4 = x[PACC], x[P4]
        a9a, art, a9b, a9d = spool_areas(weighted_differential(pa, p4, p[RATIO]), p[DP2], p[DP4])
        q_ra = (orifice_flow(a9a * p[A9A], pr - pa, cd, rho, dtr)
                + check_valve_flow(a9b * p[ACHK], pr - pa, 0.0, p[CHECK_BAND], cd, rho, dtr))
        q_lrc = orifice_flow(art * p[ART], pl - pt, cd, rho, dtr)
        q_dump = orifice_flow(a9d * p[ADUMP], pa - pt, cd, rho, dtr)
        q_net = q_ra - q_dump - relief_flow(p[KPRV], pa, p[PRV])          # Eq. 8.7
        beta_oil = bulk_modulus(max(pa, 0.0), p[BETA0], p[KBETA], p[PVAP])
        dx_out[PACC] = accumulator_compliance(pa, p[PPRE], p[VACC], p[GAMMA], beta_oil) * q_net
        p_enabl = pa if p[RC_EN] > 0.0 else pt                            # Eq. 8.3
        dx_out[P4] = (p_enabl - p4) / p[TAU]                              # Eq. 8.6
    else:
        dx_out[PACC] = 0.0
        dx_out[P4] = 0.0
    s_c = min(max(s, 0.0), p[STROKE])
    leak = p[CLEAK] * (pr - pl)
    v_r = p[VDR] + a_r * s_c
    v_l = p[VDL] + a_l * (p[STROKE] - s_c)
    dx_out[PR] = bulk_modulus(pr, p[BETA0], p[KBETA], p[PVAP]) / v_r * (q_pr - q_rt + q_acr - q_ra - a_r * sd - leak)
    dx_out[PL] = bulk_modulus(pl, p[BETA0], p[KBETA], p[PVAP]) / v_l * (q_pl - q_lt + q_acl - q_lrc + a_l * sd + leak)
    dx_out[SR] = (pr - x[SR]) / p[TAU_SENS]
    dx_out[SL] = (pl - x[SL]) / p[TAU_SENS]
    dx_out[ENERGY] = p_pump * q_pump
    aux[0], aux[1], aux[2] = qdd[0], qdd[1], qdd[2]
    aux[3], aux[4] = p_pump, q_pump
    aux[7], aux[8], aux[9] = f_cyl, s, sd


@njit(cache=True)
def advance(x: np.ndarray, t0: float, u: float, p: np.ndarray, zr: np.ndarray, h: float, steps: int,
            aux: np.ndarray) -> None:
    """``steps`` RK4 steps of size h from time t0 with the valve current held at u."""
    n = x.size
    k1, k2, k3, k4, tmp = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    M, J, v3 = np.empty((3, 3)), np.empty((2, 3)), np.empty(9)
    t = t0
    for _ in range(steps):
        rhs(t, x, u, p, zr, k1, aux, M, J, v3)
        for i in range(n):
            tmp[i] = x[i] + 0.5 * h * k1[i]
        rhs(t + 0.5 * h, tmp, u, p, zr, k2, aux, M, J, v3)
        for i in range(n):
            tmp[i] = x[i] + 0.5 * h * k2[i]
        rhs(t + 0.5 * h, tmp, u, p, zr, k3, aux, M, J, v3)
        for i in range(n):
            tmp[i] = x[i] + h * k3[i]
        rhs(t + h, tmp, u, p, zr, k4, aux, M, J, v3)
        for i in range(n):
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        t += h


@njit(cache=True)
def point_acceleration(p, x, qdd, on_boom, px, pz) -> tuple:
    """World acceleration (x, z) of a body point, without gravity."""
    J = np.empty((2, 3))
    avp = np.empty(2)
    _point(p, x[AL], x[BE], x[ALD], x[BED], on_boom, px, pz, J, avp)
    ax = avp[0] + J[0, 0] * qdd[0] + J[0, 1] * qdd[1] + J[0, 2] * qdd[2]
    az = avp[1] + J[1, 0] * qdd[0] + J[1, 1] * qdd[1] + J[1, 2] * qdd[2]
    return ax, az


def road_of(m: WheelLoader) -> RoadProfile:
    """The description's road: its file (relative to config/) or the generated ISO 8608 class."""
    r = m.drive.road
    if r.file:
        path = Path(r.file) if Path(r.file).is_absolute() else config_dir() / r.file
        return read_profile(path)
    return generate(r.iso_class, r.length, int(r.seed))


class LoaderSimulator:
    """Fixed-step RK4 of the loader with the valve current held over each call to step(); the same
    interface as :class:`~hydrodamp_plant.simulator.Simulator` (one section: the boom)."""

    def __init__(self, machine: WheelLoader, seed: int | None = 0, noise: bool = True,
                 initial_angles: dict[str, float] | None = None, road: RoadProfile | None = None):
        self.machine = machine
        self.params = pack(machine)
        self.road = road or road_of(machine)
        # road coordinate 0 under the rear axle at t = 0; the profile ramps in over LEAD_IN_M ahead
        # of the front axle, so the machine starts at rest on level ground
        dx = float(self.road.x[1] - self.road.x[0])
        xs = np.arange(0.0, self.road.x[-1], dx)
        wheelbase = machine.tractor.front_axle[0] - machine.tractor.rear_axle[0]
        ramp = np.clip((xs - wheelbase) / LEAD_IN_M, 0.0, 1.0)
        self._zr = np.ascontiguousarray((self.road.height(xs) - self.road.height(0.0)) * ramp * ramp * (3 - 2 * ramp))
        self._road_params = (dx, -machine.tractor.rear_axle[0])
        self.params[ROAD_DX], self.params[ROAD_X0] = self._road_params
        self.dt = machine.integration.step
        self.n = 1
        self.beta_min, self.beta_max = beta_range(machine.boom.cylinder)
        self.sensors = SensorModel(machine.sensors, seed=seed, enabled=noise)
        self.noise = noise
        self.initial_angles = initial_angles
        self.command = np.zeros(1)
        self.aux = np.zeros(12)
        self.reset()

    def reset(self, initial_angles: dict[str, float] | None = None) -> None:
        if initial_angles is not None:
            self.initial_angles = initial_angles
        m = self.machine
        beta = m.boom.initial
        if self.initial_angles and m.boom.name in self.initial_angles:
            beta = self.initial_angles[m.boom.name]
            if not self.beta_min <= beta <= self.beta_max:
                raise ValueError(f"initial {m.boom.angle_name} {math.degrees(beta):.1f} deg outside the cylinder's range "
                                 f"[{math.degrees(self.beta_min):.1f}, {math.degrees(self.beta_max):.1f}] deg")
        if abs(beta - m.boom.initial) > 1e-9:
            m = self.machine = _with_initial(m, beta)
            self.params = pack(m)
            self.params[ROAD_DX], self.params[ROAD_X0] = self._road_params
        self.state = initial_state(m, self.params)
        self.time = 0.0
        self.command[:] = 0.0
        self.sensors.reset()
        self._fresh = False

    def step(self, command, duration: float) -> None:
        self.command[:] = np.clip(np.asarray(command, float).reshape(-1)[:1], -1.0, 1.0)
        steps = max(1, int(round(duration / self.dt)))
        advance(self.state, self.time, float(self.command[0]), self.params, self._zr, duration / steps, steps, self.aux)
        self.time += duration
        self._fresh = False

    def invalidate(self) -> None:
        """After ``state``, ``time`` or ``command`` were set from outside: outputs are recomputed."""
        self._fresh = False

    def _outputs(self) -> None:
        if not self._fresh:
            d = np.empty(NX)
            rhs(self.time, self.state, float(self.command[0]), self.params, self._zr, d, self.aux,
                np.empty((3, 3)), np.empty((2, 3)), np.empty(9))
            qdd = self.aux[:3]
            rows = []
            for a in self.machine.sensors.accelerometers:
                ax, az = point_acceleration(self.params, self.state, qdd, a.body == "boom", a.position[0], a.position[1])
                omega = self.state[ALD] + (self.state[BED] if a.body == "boom" else 0.0)
                rows.append((ax, az, omega))
            self._acc = np.array(rows, float).reshape(-1, 3)
            self._fresh = True

    def truth(self) -> Truth:
        self._outputs()
        x, a = self.state, self.aux
        _, lever = _cylinder(self.params, x[BE])
        torque = a[7] * lever
        sec = SectionTruth(x[BE], x[BED], a[2], a[8], a[9], x[PR], x[PL], x[PR], x[PL], a[7], torque)
        return Truth(self.time, [sec], a[3], 0.0, a[3] * a[4], x[ENERGY], self._acc.copy())

    def ride(self) -> dict[str, float]:
        """The tractor and ride-control states (truth): heave z, pitch alpha, axle forces, p_Acc, p_PRC4."""
        self._outputs()
        x, a = self.state, self.aux
        return {"z": x[Z], "alpha": x[AL], "f_front": a[5], "f_rear": a[6], "p_acc": x[PACC], "p_prc4": x[P4],
                "spool": x[XV], "road_front": a[10], "road_rear": a[11]}

    def read_sensors(self) -> Reading:
        """The crane's sensor model on the lagged chamber pressures (p_WR, p_WL), the pump pressure and
        the two vertical accelerometers."""
        self._outputs()
        x = self.state
        return self.sensors.read(x[SR:SR + 1], x[SL:SL + 1], float(self.aux[3]), 0.0, self._acc)

    def angles(self) -> np.ndarray:
        return np.array([self.state[BE]])

    def measured_angle(self) -> float:
        """beta_rel as the boom-angle sensor reads it."""
        b = self.state[BE]
        if self.noise:
            b += self.machine.sensors.boom_angle.noise * self.sensors.rng.standard_normal()
        return float(b)

    def measured_angles(self) -> np.ndarray:
        """The boom angle sensor's reading as the crane-type simulators give theirs (rad)."""
        return np.array([self.measured_angle()])


def _with_initial(m: WheelLoader, beta: float) -> WheelLoader:
    return dataclasses.replace(m, boom=dataclasses.replace(m.boom, initial=float(beta)))


def initial_state(m: WheelLoader, p: np.ndarray) -> np.ndarray:
    """At rest on the road's start: tyres at their static deflection, the boom held by the raise
    chamber (rod side at 5 bar), the accumulator as the enabling valve leaves it: equal to the raise
    chamber when on (the boom settled on it), charged to the middle of 9C when off."""
    x = np.zeros(NX)
    beta = m.boom.initial
    x[BE] = beta
    _, lever = cylinder_length_lever(m.boom.cylinder, beta)
    a_r, a_l = p[AR], p[ALA]
    pl = 5e5
    pr = (boom_gravity_moment(m, beta) / lever + pl * a_l) / a_r
    x[PR], x[PL], x[SR], x[SL] = pr, pl, pr, pl
    rc = m.ride_control
    if rc.installed and rc.enabled:
        x[PACC] = x[P4] = pr
    else:
        x[PACC] = (rc.dp2 + 30e5 + rc.dp4) / 2 if rc.installed else 0.0
        x[P4] = 0.0
    return x
