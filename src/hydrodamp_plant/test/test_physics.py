"""The crane model against physics: equilibrium, conservation laws, Eq. 3.14, valves, end stops."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydrodamp_common.counterbalance_valve import opening_pilot_pressure
from hydrodamp_common.description import load_machine
from hydrodamp_common.fluid import bulk_modulus, density
from hydrodamp_common.machine import cylinder_lever, piston_areas, section_geometry
from hydrodamp_common.planar_chain import (
    joint_accelerations,
    pivots,
    point_on_link,
    potential_energy,
)
from hydrodamp_plant import boom_model as bm
from hydrodamp_plant.simulator import Simulator

CONFIG = Path(__file__).resolve().parents[3] / "config"
CRANE = load_machine(CONFIG / "crane.yaml")
G, SP = bm.pack(CRANE)
LINKS = np.ascontiguousarray(SP[:, :5])
BASE = np.array(CRANE.stand_pivot)


def gravity_torque(q, tip_mass, machine=CRANE):
    """tau_g = -dV/dq by central differences of the potential energy: independent of the Jacobians."""
    h = 1e-6
    out = np.zeros(len(q))
    for k in range(len(q)):
        qp, qm = np.array(q, float), np.array(q, float)
        qp[k] += h
        qm[k] -= h
        out[k] = -(potential_energy(qp, LINKS, BASE, tip_mass, machine.gravity)
                   - potential_energy(qm, LINKS, BASE, tip_mass, machine.gravity)) / (2 * h)
    return out


@pytest.mark.parametrize("q", [(0.8, -1.5), (0.3, -0.5), (1.0, -2.2)])
def test_chain_is_at_rest_when_torques_cancel_gravity(q):
    q = np.array(q)
    tau = -gravity_torque(q, 700.0)
    qdd = joint_accelerations(q, np.zeros(2), tau, LINKS, BASE[0], BASE[1], 700.0, 9.81)
    assert np.max(np.abs(qdd)) < 1e-6


@pytest.mark.parametrize("q", [(0.8, -1.5), (0.3, -0.5)])
def test_closed_form_gravity_torques_match_the_potential(q):
    from hydrodamp_common.planar_chain import gravity_torques
    t0, t1 = gravity_torques(np.array(q), LINKS, BASE[0], BASE[1], 9.81)
    assert t0 + 700.0 * t1 == pytest.approx(gravity_torque(np.array(q), 700.0), rel=1e-6)


def kinetic_energy(q, qd, tip_mass):
    """Sum 1/2 m v^2 + 1/2 I w^2 with point velocities by finite differences of positions."""
    h = 1e-7

    def points(qq):
        pv, th = pivots(qq, LINKS, BASE)
        pts = [point_on_link(pv, th, i, LINKS[i, 2], LINKS[i, 3]) for i in range(2)] + [tuple(pv[2])]
        return np.array(pts), th
    p1, th1 = points(q + h * qd)
    p0, th0 = points(q - h * qd)
    v = (p1 - p0) / (2 * h)
    w = (th1 - th0) / (2 * h)
    masses = [LINKS[0, 1], LINKS[1, 1], tip_mass]
    return sum(0.5 * m * (vv @ vv) for m, vv in zip(masses, v)) + sum(0.5 * LINKS[i, 4] * w[i] ** 2 for i in range(2))



@pytest.mark.parametrize("q", [(0.8, -1.5), (0.3, -0.5)])
def test_mass_matrices_give_the_kinetic_energy_and_the_dynamics(q):
    """M_0 + M_L M_1 against 1/2 qd^T M qd from point velocities, and M^-1 against the forward dynamics."""
    from hydrodamp_common.planar_chain import mass_matrices
    q = np.array(q)
    m0, m1 = mass_matrices(q, LINKS, BASE[0], BASE[1])
    mm = m0 + 700.0 * m1
    for qd in ([0.3, 0.0], [0.0, -0.4], [0.2, 0.5]):
        qd = np.array(qd)
        assert 0.5 * qd @ mm @ qd == pytest.approx(kinetic_energy(q, qd, 700.0), rel=1e-6)
    # no gravity, at rest: qdd = M^-1 tau
    tau = np.array([1000.0, -400.0])
    qdd = joint_accelerations(q, np.zeros(2), tau, LINKS, BASE[0], BASE[1], 700.0, 0.0)
    assert mm @ qdd == pytest.approx(tau, rel=1e-9)

def test_free_chain_conserves_energy():
    tip = 500.0

    def f(t, y):
        return np.concatenate([y[2:], joint_accelerations(y[:2], y[2:], np.zeros(2), LINKS, BASE[0], BASE[1], tip, 9.81)])
    y0 = np.array([0.6, -1.2, 0.3, -0.8])
    sol = solve_ivp(f, (0, 3.0), y0, rtol=1e-10, atol=1e-10, t_eval=np.linspace(0, 3, 31))
    e = [kinetic_energy(sol.y[:2, i], sol.y[2:, i], tip) + potential_energy(sol.y[:2, i], LINKS, BASE, tip, 9.81)
         for i in range(sol.y.shape[1])]
    swing = np.ptp([potential_energy(sol.y[:2, i], LINKS, BASE, tip, 9.81) for i in range(sol.y.shape[1])])
    assert swing > 1000.0  # the chain really moved
    assert np.ptp(e) < 1e-6 * swing


def settle(sim, seconds, command=(0.0, 0.0)):
    for _ in range(int(seconds / 0.002)):
        sim.step(command, 0.002)
    return sim.truth()


@pytest.mark.parametrize("load", [0.0, 500.0, 1000.0])
@pytest.mark.parametrize("psi_deg", [75.0, 110.0, 145.0])
def test_static_equilibrium_chamber_pressures_balance_gravity(load, psi_deg):
    m = CRANE.with_load(load)
    sim = Simulator(m, noise=False, initial_angles={"main_boom": math.radians(40), "outer_boom": math.radians(psi_deg)})
    # start away from equilibrium: the model has to find it by itself
    sim.state[bm.NS + bm.P_CR] *= 1.03
    tr = settle(sim, 6.0)
    q = np.array([tr.sections[k].angle - s.joint.angle_offset for k, s in enumerate(m.sections)])
    tau_g = gravity_torque(q, load, m)
    for k, s in enumerate(m.sections):
        st = tr.sections[k]
        assert abs(st.rate) < 5e-4  # friction at this rate is < 0.1 % of the force
        a_r, a_l = piston_areas(s.cylinder)
        f_hyd = st.p_cr * a_r - st.p_cl * a_l
        f_gravity = -tau_g[k] / cylinder_lever(s.cylinder, q[k])
        assert f_hyd == pytest.approx(f_gravity, rel=0.01, abs=200.0)
        assert f_gravity > 1000.0  # the held load is real


def test_closed_chamber_conserves_oil_mass():
    """After a sudden stop both counterbalance valves are shut: the chamber's oil mass rho(p) V is constant."""
    secs = [dataclasses.replace(s, cylinder=dataclasses.replace(s.cylinder, leakage=0.0)) for s in CRANE.sections]
    m = dataclasses.replace(CRANE, sections=secs)
    sim = Simulator(m, noise=False)
    settle(sim, 1.5, (0.0, 1.0))           # raise the outer boom ...
    settle(sim, 0.3)                       # ... sudden stop: valves close
    s = m.sections[1]
    a_r, a_l = piston_areas(s.cylinder)
    f = m.fluid

    def chamber_masses():
        st = sim.truth().sections[1]
        v_r = s.cylinder.dead_volume_bore + a_r * st.stroke
        v_l = s.cylinder.dead_volume_rod + a_l * (s.cylinder.stroke - st.stroke)
        return (density(st.p_cr, f.density, f.bulk_modulus_p0, f.bulk_modulus_slope) * v_r,
                density(st.p_cl, f.density, f.bulk_modulus_p0, f.bulk_modulus_slope) * v_l, st.p_cr)
    m0 = chamber_masses()
    masses, pressures = [], []
    for _ in range(500):
        sim.step((0.0, 0.0), 0.002)
        assert sim.state[bm.NS + bm.CBV_R] < 1e-6 and sim.state[bm.NS + bm.CBV_L] < 1e-6  # both shut
        mr, ml, p = chamber_masses()
        masses.append((mr, ml))
        pressures.append(p)
    masses = np.array(masses)
    assert np.ptp(pressures) > 10e5            # the boom is oscillating
    assert np.max(np.abs(masses[:, 0] / m0[0] - 1)) < 2e-5
    assert np.max(np.abs(masses[:, 1] / m0[1] - 1)) < 2e-5


def test_small_signal_frequency_matches_eq_3_14():
    """One section, no gravity, valve closed: omega_N^2 = (K_HR + K_HL) / M_I (Eq. 3.9, 3.14)."""
    s = CRANE.section("outer_boom")
    s = dataclasses.replace(s, cylinder=dataclasses.replace(s.cylinder, leakage=0.0))
    load = 500.0
    m = dataclasses.replace(CRANE, sections=[s], gravity=0.0, stand_pivot=[0.0, 0.0]).with_load(load)
    sim = Simulator(m, noise=False)
    sim.state[bm.QD] = 0.002                   # a small kick, rad/s
    ts, qd = [], []
    for i in range(1500):
        sim.step((0.0,), 0.0005)
        ts.append(sim.time)
        qd.append(sim.state[bm.QD])
    qd = np.array(qd)
    crossings = np.array(ts)[1:][np.diff(np.sign(qd)) != 0]
    period = 2 * np.mean(np.diff(crossings))
    # analytic: Eq. 3.9 stiffness at the chambers' pressure, inertia about the pivot, Eq. 3.14
    tr = sim.truth().sections[0]
    q0 = s.joint.initial - s.joint.angle_offset
    r = cylinder_lever(s.cylinder, q0)
    a_r, a_l = piston_areas(s.cylinder)
    x0 = section_geometry(s).stroke_at(s.cylinder, q0)
    v_r = s.cylinder.dead_volume_bore + a_r * x0
    v_l = s.cylinder.dead_volume_rod + a_l * (s.cylinder.stroke - x0)
    f = m.fluid
    k_h = (a_r ** 2 * bulk_modulus(tr.p_cr, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure) / v_r
           + a_l ** 2 * bulk_modulus(tr.p_cl, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure) / v_l)
    lk = s.link
    inertia = lk.inertia + lk.mass * (lk.com[0] ** 2 + lk.com[1] ** 2) + load * lk.length ** 2
    m_i = inertia / r ** 2
    omega_n = math.sqrt(k_h / m_i)
    zeta = s.cylinder.viscous_friction / (2 * math.sqrt(k_h * m_i))
    omega_d = omega_n * math.sqrt(1 - zeta ** 2)
    assert 2 * math.pi / period == pytest.approx(omega_d, rel=0.02)
    assert 1.0 < omega_n / (2 * math.pi) < 20.0


def test_counterbalance_holds_the_load_with_zero_command():
    sim = Simulator(CRANE.with_load(1000.0), noise=False,
                    initial_angles={"main_boom": math.radians(45), "outer_boom": math.radians(120)})
    settle(sim, 0.5)
    a0 = sim.angles().copy()
    settle(sim, 10.0)
    assert np.max(np.abs(np.degrees(sim.angles() - a0))) < 0.05


def test_counterbalance_opens_at_the_set_pilot_pressure():
    """Lowering on a slow lever ramp: the boom starts down only when p_WL reaches Eq. 6.19's threshold."""
    m = CRANE.with_load(500.0)
    cb = m.section("outer_boom").counterbalance
    sim = Simulator(m, noise=False, initial_angles={"main_boom": math.radians(45), "outer_boom": math.radians(120)})
    settle(sim, 0.5)
    rows = []
    for i in range(4000):
        sim.step((0.0, -min(1.0, i * 0.002 / 8.0)), 0.002)
        st = sim.truth().sections[1]
        crack = opening_pilot_pressure(st.p_cr, st.p_wr, cb.spring_setting, cb.pilot_ratio,
                                       cb.inlet_area_ratio, cb.outlet_area_ratio)
        rows.append((st.p_wl, crack, st.stroke_rate))
        if st.stroke_rate < -2e-3:
            break
    rows = np.array(rows)
    assert rows[-1, 2] < -2e-3, "the boom never came down"
    assert rows[-1, 0] >= rows[-1, 1] - 2e5          # moving: pilot pressure at or above the threshold
    below = rows[:, 0] < rows[:, 1] - 5e5
    assert below.sum() > 100                          # a long stretch of pressurised pilot below threshold ...
    assert np.max(np.abs(rows[below, 2])) < 1e-3      # ... during which the valve held


@pytest.mark.parametrize("command, end", [(-1.0, "retracted"), (1.0, "extended")])
def test_end_stops_stop_the_boom(command, end):
    s = CRANE.section("outer_boom")
    sim = Simulator(CRANE, noise=False)
    tr = settle(sim, 12.0 if command > 0 else 4.0, (0.0, command))
    st = tr.sections[1]
    if end == "retracted":
        assert -2e-3 < st.stroke < 1e-3
    else:
        assert s.cylinder.stroke - 1e-3 < st.stroke < s.cylinder.stroke + 2e-3
    assert abs(st.stroke_rate) < 1e-3
