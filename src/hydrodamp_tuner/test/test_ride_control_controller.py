"""What the wheel loader asks of the controller (seed 10.1, Fig. 80): the boom angle compensator,
one pressure sensor, and the angle_hold block of the schedule; and the loop on the loader core."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import OperatorProfile
from hydrodamp_controller.boom_angle_compensator import (
    AngleHoldConfig,
    BoomAngleCompensator,
)
from hydrodamp_controller.controller import DampingController
from hydrodamp_controller.gain_schedule import (
    LoweringBalance,
    constant_schedule,
    parse_schedule,
)
from hydrodamp_controller.rest_watch import RestWatchConfig
from hydrodamp_controller.supervisor import Mode, SupervisorConfig
from hydrodamp_controller.valve_command import MeteringMap
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.plan import load_plan

DT = 0.002
HOLD = AngleHoldConfig(kp=2.0, ki=1.0, limit=0.1)


def test_the_compensator_pushes_back_towards_the_angle_of_release():
    c = BoomAngleCompensator(HOLD, DT)
    assert c.step(0.0, 1.2) == 0.0                      # the release angle is the target
    assert c.step(0.0, 1.19) > 0.0                       # boom sank: raise
    assert c.step(0.0, 1.21) < 0.0
    # the integral removes a steady error: a constant 0.005 rad sag is answered more and more
    u = [c.step(0.0, 1.195) for _ in range(500)]
    assert u[-1] > u[0] > 0.0
    # output limited, and no wind-up: back at the target the correction falls at once below the limit
    for _ in range(5000):
        assert abs(c.step(0.0, 1.0)) <= HOLD.limit + 1e-12
    assert c.step(0.0, 1.2) < HOLD.limit


def test_a_moving_lever_hands_over_and_a_new_release_sets_a_new_target():
    c = BoomAngleCompensator(HOLD, DT)
    c.step(0.0, 1.2)
    assert c.step(0.5, 1.0) == 0.0                       # the operator moves the boom: no hold
    assert c.step(0.0, 1.4) == 0.0                       # released at 1.4: the new carry angle
    assert c.step(0.0, 1.39) > 0.0


def test_one_pressure_sensor_is_enough_and_the_hold_acts_in_the_controller():
    sched = constant_schedule(["boom"], {"boom": {"raise": (-0.02, 0, 0), "lower": (-0.02, 0, 0)}},
                              "raise_pressure", 0.5, {"boom": HOLD})
    ctl = DampingController(["boom"], DT, sched, SupervisorConfig(authority=0.3, recovery_hold_s=0.0, recovery_ramp_s=0.0))
    out = None
    for k in range(50):
        # no lower-workport sensor at all: NaN there must not send the section to its fallback
        out = ctl.step([0.0], [60e5], [math.nan], [0.0], angles=[math.radians(70.0) - (0.002 if k > 10 else 0.0)],
                       estimate_age=0.0)
    assert ctl.status[0].mode == Mode.DAMPING, ctl.status[0].reason
    assert out[0] > 0.0                                  # the sag of the angle is corrected upwards
    out = ctl.step([0.0], [math.nan], [math.nan], [0.0], angles=[math.radians(70.0)], estimate_age=0.0)
    assert ctl.status[0].mode == Mode.FALLBACK and out[0] == 0.0


def test_angle_hold_in_the_schedule_reads_back_and_bad_values_are_refused():
    sched = constant_schedule(["boom"], feedback="raise_pressure", angle_hold={"boom": HOLD})
    data = yaml.safe_load(sched.to_yaml())
    again = parse_schedule(data, ["boom"])
    assert again.angle_hold["boom"].kp == pytest.approx(HOLD.kp)
    assert again.feedback == "raise_pressure"
    data["angle_hold"]["boom"]["limit"] = 3
    with pytest.raises(ConfigError, match=r"angle_hold.boom.limit.*\[0, 1\]"):
        parse_schedule(data, ["boom"])
    data["angle_hold"] = {"stick": {"kp_per_deg": 0.1}}
    with pytest.raises(ConfigError, match="angle_hold.stick.*not a section"):
        parse_schedule(data, ["boom"])


# the shipped loader plans' watch at rest: the ride control moves the boom with the road
RIDE_WATCH = RestWatchConfig(travel_deg=5.0, creep_deg=1.0, one_way=False, hold_deg=5.0)


def test_on_the_loader_the_hold_keeps_the_carry_angle_the_damping_alone_would_lose():
    """With the flows at rest left unbalanced, a zero-mean correction moves more oil down (A -> T
    across p_WR) than up (P -> A across the margin) and the boom wanders; with the flows balanced
    (valve_command's default) the damping alone stays close, and the angle hold keeps it."""
    m = load_machine(config_dir() / "wheel_loader.yaml")
    profile = OperatorProfile("drive", 12.0, {"boom": np.array([[0.0, 0.0]])}, 2250.0, {})
    sup = SupervisorConfig(authority=0.5, slew_rate=50.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    end = {}
    for hold, balanced in ((None, False), ({"boom": AngleHoldConfig(5.7, 5.7, 0.15)}, True), (None, True)):
        sched = constant_schedule(["boom"], {"boom": {"raise": (-0.03, 0, -0.002), "lower": (-0.03, 0, -0.002)}},
                                  "raise_pressure", 0.5, hold, rest_watch=RIDE_WATCH)
        run = run_closed_loop(m, profile, sched, load=2250.0, delay_samples=1, supervisor=sup, balance_at_rest=balanced)
        assert np.abs(run.currents[:, 0]).max() > 0.05   # the valve does work against the road
        end[(hold is not None, balanced)] = math.degrees(run.angles[-1, 0])
        assert run.accelerometer_names == ("cab", "bucket")
    assert abs(end[(True, True)] - 70.0) < 0.5           # held (Fig. 80)
    # the unbalanced zero-mean correction lets the boom wander, until the rest watch withdraws it
    # beyond its creep bound (1 deg; 1.45 deg at the end, 2.2 deg without the watch)
    assert abs(end[(False, False)] - 70.0) > 1.0
    assert abs(end[(False, True)] - 70.0) < 0.5          # balanced at rest it does not


def _overlap_controller(overlap: float, balance: LoweringBalance | None = None) -> DampingController:
    sched = constant_schedule(["boom"], {"boom": {"raise": (-0.02, 0, 0), "lower": (-0.02, 0, 0)}},
                              "raise_pressure", 0.5, valve_overlap=overlap, lowering_balance=balance)
    return DampingController(["boom"], DT, sched, SupervisorConfig(authority=0.5, slew_rate=1e6,
                                                                   recovery_hold_s=0.0, recovery_ramp_s=0.0))


def test_a_correction_at_rest_jumps_the_valve_overlap_and_a_metering_lever_gets_it_as_it_is():
    """The correction is a demand for metered opening (valve_command): with the lever at rest the
    current jumps the overlap, i = overlap + (1 - overlap) Delta m on a linear edge; with a metering
    lever the demand adds to the lever's own opening, i = C + (1 - overlap) Delta m; none passes the
    lever as it is."""
    shaper = MeteringMap.linear(0.05)
    demands = np.linspace(-0.2, 0.2, 41)
    at_rest = np.array([shaper.command(0.0, d) for d in demands])
    assert at_rest == pytest.approx(np.sign(demands) * (0.05 + 0.95 * np.abs(demands)), abs=1e-12)
    metering = np.array([shaper.command(0.5, d) for d in demands])
    assert metering == pytest.approx(0.5 + 0.95 * demands, abs=1e-12)
    assert shaper.command(0.5, 0.0) == 0.5 and shaper.command(0.02, 0.0) == 0.02    # inside the overlap: as it is
    # through the controller: a ringing at rest gets corrections, each one beyond the overlap
    t = np.arange(1500) * DT
    p = 60e5 + 3e5 * np.sin(2 * np.pi * 2.0 * t)        # a 2 Hz ride oscillation of 3 bar
    jumped = _overlap_controller(0.05)
    b = np.array([jumped.step([0.0], [pk], [math.nan], [0.0])[0] for pk in p])
    assert np.count_nonzero(b) > 100 and np.all(np.abs(b[b != 0.0]) > 0.05)
    quiet = _overlap_controller(0.05)
    rng = np.random.default_rng(2)
    out = [quiet.step([0.0], [60e5 + 0.3e5 * rng.standard_normal()], [math.nan], [0.0])[0] for _ in range(1500)]
    assert np.all(np.array(out) == 0.0)                  # sensor noise alone: exactly zero current at rest


def test_low_pass_and_overlap_read_back_and_bad_values_are_refused():
    sched = constant_schedule(["boom"], feedback="raise_pressure", hp_cutoff_hz=0.5, lp_cutoff_hz=2.0, valve_overlap=0.05)
    data = yaml.safe_load(sched.to_yaml())
    again = parse_schedule(data, ["boom"])
    assert (again.lp_cutoff_hz, again.valve_overlap) == (2.0, 0.05)
    balanced = constant_schedule(["boom"], feedback="raise_pressure", valve_overlap=0.05,
                                 lowering_balance=LoweringBalance(0.778, 20e5))
    assert parse_schedule(yaml.safe_load(balanced.to_yaml()), ["boom"]).lowering_balance == LoweringBalance(0.778, 20e5)
    for key, bad, msg in (("lp_cutoff_hz", 0.2, "between hp_cutoff_hz"), ("valve_overlap", 0.7, r"\[0, 0.5\)"),
                          ("valve_overlap", "5 %", r"\[0, 0.5\)"),
                          ("lowering_balance", {"area_ratio": 0.8}, r"\{area_ratio, margin_bar\}"),
                          ("lowering_balance.margin_bar", {"area_ratio": 0.8, "margin_bar": 0.0}, r"\[1, 100\]")):
        with pytest.raises(ConfigError, match=f"{key}.*{msg}"):
            parse_schedule({**data, key.split(".")[0]: bad}, ["boom"])
    with pytest.raises(ConfigError, match="lowering_balance.*give valve_overlap too"):
        parse_schedule({**data, "valve_overlap": 0.0, "lowering_balance": {"area_ratio": 0.8, "margin_bar": 20}}, ["boom"])


def test_on_the_loader_the_low_pass_lets_a_gain_that_damps_the_bucket_stay_stable():
    """The boom's oil-spring mode (~13 Hz) goes unstable at a pressure gain that acts on the 1.5 Hz
    bucket mode; a 2 Hz low-pass keeps the loop's gain low up there (8 s of the seed's drive)."""
    m = load_machine(config_dir() / "wheel_loader.yaml")
    profile = OperatorProfile("drive", 8.0, {"boom": np.array([[0.0, 0.0]])}, 2250.0, {})
    sup = SupervisorConfig(authority=0.5, slew_rate=50.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    hold = {"boom": AngleHoldConfig(5.7, 5.7, 0.15)}

    def bucket(lp, gain=-0.3):
        g = (gain, 0.0, 0.0)
        sched = constant_schedule(["boom"], {"boom": {"raise": g, "lower": g}}, "raise_pressure", 0.5, hold,
                                  lp_cutoff_hz=lp, valve_overlap=0.05, rest_watch=RIDE_WATCH)
        run = run_closed_loop(m, profile, sched, load=2250.0, delay_samples=1, supervisor=sup)
        late = run.time > 1.5
        return np.sum(np.abs(run.accelerometers[late, 1, 1])) * DT

    base = bucket(None, 0.0)
    assert bucket(2.0) < 0.75 * base                     # damped
    # the same gain without the low-pass: unstable, until the rest watch withdraws the correction (the
    # boom's travel beyond 5 deg): 1.29 x the undamped bucket's vibration, 1.5 x without the watch
    assert bucket(None) > 1.2 * base


def test_a_lowering_correction_at_rest_is_scaled_to_the_raise_flow_gain():
    balance = LoweringBalance(area_ratio=0.8, margin_pa=20e5)
    t = np.arange(1500) * DT
    p = 60e5 + 3e5 * np.sin(2 * np.pi * 2.0 * t)
    for lever in (0.0, 0.5):
        plain = _overlap_controller(0.05)
        balanced = _overlap_controller(0.05, balance)
        a = np.array([plain.step([lever], [pk], [math.nan], [0.0])[0] for pk in p]) - lever
        b = np.array([balanced.step([lever], [pk], [math.nan], [0.0])[0] for pk in p]) - lever
        if lever == 0.0:
            up, down = a > 0.0, a < 0.0
            assert up.any() and down.any()
            assert b[up] == pytest.approx(a[up], abs=1e-12)           # raising: as it is
            # lowering: the correction inside the jump scaled by 0.8 sqrt(20 bar / p_WR)
            expected = -0.05 + (a[down] + 0.05) * 0.8 * np.sqrt(20e5 / p[down])
            assert b[down] == pytest.approx(expected, abs=1e-12)
        else:
            assert b == pytest.approx(a, abs=1e-12)                   # a metering lever: one edge, no scaling
    assert balance.factor(5e5) == pytest.approx(0.8)                  # below the margin: bounded


def test_on_the_loader_the_balance_makes_an_oscillating_correction_leave_the_boom_where_it_was():
    """The physics behind lowering_balance: at rest an alternating valve current of equal size each
    way sinks the boom (A -> T meters across the whole raise pressure, P -> A across the margin);
    scaled by the shipped plan's balance at the carry pressure it moves as much oil up as down."""
    m = load_machine(config_dir() / "wheel_loader.yaml")
    m = dataclasses.replace(m, drive=dataclasses.replace(m.drive, speed=0.0))
    balance = load_plan("tuning_wheel_loader_accel").lowering_balance
    v = m.boom.valve
    assert balance.area_ratio == pytest.approx(v.supply_to_workport.max_area / v.workport_to_tank.max_area, rel=0.01)
    assert balance.margin_pa == pytest.approx(v.margin)
    rest = run_closed_loop(m, OperatorProfile("rest", 0.5, {"boom": np.array([[0.0, 0.0]])}, 2250.0,
                                              {"boom": math.radians(70)}), None, load=2250.0, noise=False)
    k = balance.factor(float(rest.p_wr[-1, 0]))
    t = np.arange(0.0, 4.0, DT)
    square = np.sign(np.sin(2 * np.pi * 2.0 * t + 1e-9))              # 2 Hz, 0.1 beyond the 5 % overlap
    drift = {}
    for name, down in (("equal", 1.0), ("balanced", k)):
        lever = np.where(square > 0, 0.05 + 0.1, -(0.05 + 0.1 * down))
        prof = OperatorProfile("square", 4.0, {"boom": np.column_stack([t, lever])}, 2250.0, {"boom": math.radians(70)})
        run = run_closed_loop(m, prof, None, load=2250.0, noise=False)
        drift[name] = math.degrees(run.angles[-1, 0] - run.angles[0, 0])
    assert drift["equal"] < -1.0                                      # sinks
    assert abs(drift["balanced"]) < 0.25 * abs(drift["equal"])
