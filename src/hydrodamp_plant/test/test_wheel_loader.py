"""The wheel loader model (seed ch. 8-9) against analytic results: statics, the road's delay between
the axles, the boom's hydraulic spring, the load-sensing valve, the accumulator's gas law, the ride
control spool, ISO 8608 roads, and bad descriptions refused with key and reason."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml
from scipy import signal

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.fluid import bulk_modulus
from hydrodamp_common.wheel_loader import cylinder_length_lever, piston_areas
from hydrodamp_plant.loader_dynamics import LoaderSimulator
from hydrodamp_plant.ride_control import (
    P_ATM,
    accumulator_compliance,
    gas_stiffness,
    gas_volume,
    spool_areas,
)
from hydrodamp_plant.road_profile import (
    ISO_CLASSES,
    RoadProfile,
    generate,
    iso_psd,
    read_profile,
)

CONFIG = config_dir()
LOADER = load_machine(CONFIG / "wheel_loader.yaml")


def _still(m):
    return dataclasses.replace(m, drive=dataclasses.replace(m.drive, speed=0.0))


def _run(sim, seconds, u=0.0, dt=0.002, record=None):
    out = []
    for _ in range(int(round(seconds / dt))):
        sim.step([u], dt)
        if record is not None:
            out.append(record(sim))
    return np.array(out)


def test_at_rest_on_level_ground_the_machine_stays_put():
    sim = LoaderSimulator(_still(LOADER), noise=False)
    a = _run(sim, 1.0, record=lambda s: s.truth().accelerometers[:, 1])
    assert np.abs(a).max() < 1e-3
    r = sim.ride()
    tr = sim.truth()
    assert math.degrees(tr.sections[0].angle) == pytest.approx(70.0, abs=0.01)
    # the axle loads carry the whole machine
    w = (LOADER.tractor.mass + LOADER.boom.link.mass + LOADER.bucket.mass + LOADER.load.mass) * LOADER.gravity
    assert r["f_front"] + r["f_rear"] == pytest.approx(w, rel=1e-4)
    assert r["f_front"] > r["f_rear"] > 0


def test_the_rear_axle_meets_the_front_axles_bump_a_wheelbase_later(tmp_path):
    bump = tmp_path / "bump.csv"
    x = np.arange(0.0, 60.0, 0.01)
    z = 0.05 * np.exp(-((x - 25.0) / 0.3) ** 2)
    bump.write_text("x_m, z_m\n" + "\n".join(f"{a:.3f}, {b:.6f}" for a, b in zip(x, z)))
    sim = LoaderSimulator(LOADER, noise=False, road=read_profile(bump))
    rec = _run(sim, 3.0, dt=0.001, record=lambda s: [s.ride()[k] for k in ("road_front", "road_rear", "f_front", "f_rear")])
    t = np.arange(1, len(rec) + 1) * 0.001
    wheelbase = LOADER.tractor.front_axle[0] - LOADER.tractor.rear_axle[0]
    v = LOADER.drive.speed
    t_front, t_rear = t[np.argmax(rec[:, 0])], t[np.argmax(rec[:, 1])]
    assert t_rear - t_front == pytest.approx(wheelbase / v, abs=0.002)
    # the front meets it when the front axle reaches x = 25 m (road x = 0 under the rear axle at t = 0)
    assert t_front == pytest.approx((25.0 - wheelbase) / v, abs=0.002)
    assert rec[:, 0].max() == pytest.approx(0.05, rel=0.01)
    # each tyre's force peaks as its axle goes over the bump, and a tyre pushes, never pulls
    assert abs(t[np.argmax(rec[:, 2])] - t_front) < 0.1 and abs(t[np.argmax(rec[:, 3])] - t_rear) < 0.1
    assert rec[:, 2:].min() >= 0.0


def test_the_boom_bounces_on_its_hydraulic_spring():
    """Tractor made immovable: beta_rel rings at sqrt(k / I), k = (dL/dbeta)^2 sum beta A^2 / V."""
    m = _fixed_tractor(LOADER)
    sim = LoaderSimulator(m, noise=False)
    sim.state[2] += math.radians(0.05)                       # beta_rel nudged
    pr, pl = sim.state[8], sim.state[9]
    f_measured = _ring_frequency(sim, 1.0, 0.0005)
    c, f = m.boom.cylinder, m.fluid
    length, lever = cylinder_length_lever(c, m.boom.initial)
    a_r, a_l = piston_areas(c)
    s = length - c.retracted_length
    k = lever ** 2 * (bulk_modulus(pr, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure) * a_r ** 2 / (c.dead_volume_bore + a_r * s)
                      + bulk_modulus(pl, f.bulk_modulus_p0, f.bulk_modulus_slope, f.vapour_pressure) * a_l ** 2 / (c.dead_volume_rod + a_l * (c.stroke - s)))
    assert f_measured == pytest.approx(math.sqrt(k / _boom_inertia(m)) / (2 * math.pi), rel=0.03)


def _fixed_tractor(m):
    m = _still(m)
    return dataclasses.replace(m, tractor=dataclasses.replace(m.tractor, mass=1e6, pitch_inertia=1e7),
                               boom=dataclasses.replace(m.boom, cylinder=dataclasses.replace(m.boom.cylinder, viscous_friction=0.0)))


def _boom_inertia(m):
    inertia = 0.0
    for mass, (bx, bz), i_c in ((m.boom.link.mass, m.boom.link.com, m.boom.link.inertia),
                                (m.bucket.mass + m.load.mass, m.bucket.position, m.bucket.inertia)):
        inertia += mass * (bx * bx + bz * bz) + i_c
    return inertia


def _ring_frequency(sim, seconds, dt):
    beta = _run(sim, seconds, dt=dt, record=lambda s: s.truth().sections[0].angle)
    y = beta - beta[len(beta) // 2:].mean()
    crossings = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    return (len(crossings) - 1) / ((crossings[-1] - crossings[0]) * dt)


def test_with_ride_control_on_the_boom_rides_on_the_gas_spring():
    """Enabled, the raise chamber sees the accumulator: k = (dL/dbeta)^2 gamma p A^2 / V_gas (8.11)."""
    m = _fixed_tractor(LOADER.with_ride_control(True))
    sim = LoaderSimulator(m, noise=False)
    sim.state[2] += math.radians(0.5)
    f_measured = _ring_frequency(sim, 6.0, 0.001)
    rc, c = m.ride_control, m.boom.cylinder
    _, lever = cylinder_length_lever(c, m.boom.initial)
    a_r, _ = piston_areas(c)
    k = lever ** 2 * gas_stiffness(sim.ride()["p_acc"], rc.precharge, rc.accumulator_volume, rc.polytropic_exponent, a_r)
    assert f_measured == pytest.approx(math.sqrt(k / _boom_inertia(m)) / (2 * math.pi), rel=0.1)


def test_the_post_compensated_valve_meters_the_same_flow_whatever_the_load():
    speeds = []
    for load in (0.0, LOADER.load.max_mass):
        sim = LoaderSimulator(_still(LOADER.with_load(load)), noise=False)
        _run(sim, 0.6, u=1.0)
        tr = sim.truth()
        speeds.append(tr.sections[0].stroke_rate)
        v = LOADER.boom.valve
        q = 0.7 * v.supply_to_workport.max_area * math.sqrt(2 * v.margin / LOADER.fluid.density)
        a_r, _ = piston_areas(LOADER.boom.cylinder)
        assert tr.sections[0].stroke_rate == pytest.approx(q / a_r, rel=0.03)
        # the pump holds the load pressure plus the margin, and that is what it costs
        assert tr.p_supply == pytest.approx(tr.sections[0].p_wr + v.margin, rel=0.02)
        assert tr.supply_power == pytest.approx(tr.p_supply * q, rel=0.03)
    assert speeds[0] == pytest.approx(speeds[1], rel=0.02)


def test_the_accumulator_follows_the_polytropic_gas_law():
    v, p0, gamma, beta = 4e-3, 40e5, 1.4, 1.6e9
    p, vol = 40.0001e5, 0.0
    dv = 1e-7
    while vol < 1.5e-3:
        p += accumulator_compliance(p, p0, v, gamma, beta) * dv
        vol += dv
    expected = (p0 + P_ATM) * (v / (v - vol)) ** gamma - P_ATM
    assert p == pytest.approx(expected, rel=0.01)
    assert gas_volume(p, p0, v, gamma) == pytest.approx(v - vol, rel=0.01)
    # below the precharge only the dead volume V/1000 of oil is compressed (Table 8)
    assert accumulator_compliance(10e5, p0, v, gamma, beta) == pytest.approx(beta / (v / 1000))


@pytest.mark.parametrize("dp_bar, open_paths", [(-20, {0, 1}), (25, {0, 1, 2}), (60, {2}), (100, set()),
                                                (170, {3})])
def test_the_stabilizing_spool_positions(dp_bar, open_paths):
    areas = spool_areas(dp_bar * 1e5, 50e5, 150e5)
    assert {i for i, a in enumerate(areas) if a > 0.0} == open_paths


def test_iso_8608_roads_have_their_class_spectrum():
    road = generate("C", 400.0, seed=3)
    dx = road.x[1] - road.x[0]
    f, pxx = signal.welch(road.z, fs=1 / dx, nperseg=8192)
    band = (f > 0.05) & (f < 2.0)
    ratio = pxx[band] / iso_psd(f[band], "C")
    assert np.median(ratio) == pytest.approx(1.0, abs=0.15)
    n = np.arange(1, 10_000) / 400.0
    inside = (n >= 0.01) & (n <= 3.0)
    assert np.var(road.z) == pytest.approx(np.sum(iso_psd(n[inside], "C")) / 400.0, rel=0.01)
    assert np.array_equal(generate("C", 400.0, seed=3).z, road.z)
    assert ISO_CLASSES["D"] == pytest.approx(4 * ISO_CLASSES["C"])
    assert isinstance(road, RoadProfile) and road.periodic


def test_a_road_file_is_read_and_a_bad_one_refused(tmp_path):
    good = tmp_path / "road.csv"
    good.write_text("x_m, z_m\n0, 0\n1, 0.01\n2, 0.0\n")
    r = read_profile(good)
    assert r.height(1.5) == pytest.approx(0.005)
    bad = tmp_path / "bad.csv"
    bad.write_text("x_m, z_m\n0, 0\n1, oops\n")
    with pytest.raises(ConfigError, match="bad.csv:3"):
        read_profile(bad)


@pytest.mark.parametrize("mutate, key, reason", [
    (lambda d: d["drive"]["road"].update(iso_class="Q"), "drive.road.iso_class", "ISO 8608"),
    (lambda d: d["ride_control"].update(dp4_bar=60), "ride_control.dp4_bar", "dp2 \\+ 30 bar"),
    (lambda d: d["boom"].update(initial_deg=20), "boom.initial_deg", "outside the cylinder's range"),
    (lambda d: d["ride_control"].update(enabled="yes"), "ride_control.enabled", "true or false"),
    (lambda d: d["tyres"]["front"].pop("stiffness_n_m"), "tyres.front.stiffness_n_m", "missing"),
])
def test_bad_loader_descriptions_are_refused_with_key_and_reason(tmp_path, mutate, key, reason):
    d = yaml.safe_load((CONFIG / "wheel_loader.yaml").read_text())
    mutate(d)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(ConfigError, match=f"{key}.*{reason}"):
        load_machine(p)
