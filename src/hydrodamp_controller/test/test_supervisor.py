"""Safety supervisor and the controller around it: every fallback path, recovery, limits, no creep."""
import math

import numpy as np
import pytest

from hydrodamp_controller.controller import DampingController
from hydrodamp_controller.gain_schedule import constant_schedule, parse_schedule
from hydrodamp_controller.supervisor import Mode, SupervisorConfig

DT = 0.002
SECTIONS = ["main_boom", "outer_boom"]


def controller(feedback="pressure", gains=(-0.5, 0.0, 0.0), **cfg):
    sched = constant_schedule(SECTIONS, {s: {"raise": gains, "lower": gains} for s in SECTIONS}, feedback)
    cfg.setdefault("recovery_hold_s", 0.1)
    cfg.setdefault("recovery_ramp_s", 0.1)
    deadband = cfg.pop("deadband", None)
    return DampingController(SECTIONS, DT, sched, SupervisorConfig(**cfg), deadband=deadband)


def ringing(t):
    """A boom ringing at 3 Hz on 100 bar: +/-20 bar on the raise workport."""
    return 100e5 + 20e5 * math.sin(2 * math.pi * 3.0 * t)


def drive(ctl, seconds, t0=0.0, command=(0.0, 0.5), age=0.0, p_raise=None, **kw):
    """The controller on synthetic pressures; a joint angle that stays put for the rest watch
    unless ``angles`` is given (without one the watch ends any correction at rest after settle_s)."""
    kw.setdefault("angles", [0.6, 0.6])
    kw.setdefault("estimate_age", 0.0)
    out = []
    for i in range(int(round(seconds / DT))):
        t = t0 + i * DT
        pr = ringing(t) if p_raise is None else p_raise
        out.append(ctl.step(np.array(command), np.array([pr, pr]), np.array([20e5, 20e5]),
                            np.array([age, age]), **kw))
    return np.array(out)


def settled(ctl):
    drive(ctl, 1.0)
    assert all(s.mode is Mode.DAMPING for s in ctl.status)


def test_damping_adds_a_correction_within_authority_and_slew():
    ctl = controller(gains=(-5.0, 0.0, 0.0), authority=0.2, slew_rate=5.0, deadband=0.0)
    settled(ctl)
    out = drive(ctl, 1.0, t0=1.0)
    corr = out[:, 1] - 0.5
    assert np.max(np.abs(corr)) == pytest.approx(0.2, abs=1e-9)       # -5/MPa * 2 MPa saturates at 0.2
    assert np.max(np.abs(np.diff(corr))) <= 5.0 * DT + 1e-12           # slew 5 /s
    assert np.all(np.abs(out) <= 1.0)


def test_output_stays_in_range_at_full_command():
    ctl = controller(gains=(-5.0, 0.0, 0.0), authority=0.3)
    settled(ctl)
    out = drive(ctl, 1.0, command=(1.0, -1.0))
    assert out.max() <= 1.0 and out.min() >= -1.0
    assert out[:, 0].min() < 0.9                                         # the correction still acts downwards


@pytest.mark.parametrize("fault,expect", [
    (dict(age=0.2), "stale"),
    (dict(p_raise=float("nan")), "NaN"),
    (dict(p_raise=620e5), "out of range"),
])
def test_a_bad_pressure_falls_back_to_the_operator_command_in_the_same_period(fault, expect):
    ctl = controller()
    settled(ctl)
    out = drive(ctl, DT, t0=1.0, command=(0.3, 0.5), **fault)
    assert out[0] == pytest.approx([0.3, 0.5], abs=0.0)                 # pass-through, this very sample
    assert ctl.status[1].mode is Mode.FALLBACK and expect in ctl.status[1].reason


def test_an_invalid_estimate_falls_back_when_the_rod_motion_is_the_feedback():
    ctl = controller("rod", gains=(2.0, 0.0, 0.0))
    kw = dict(stroke=np.array([0.3, 0.2]), estimate_age=0.0, estimate_valid=True)
    drive(ctl, 1.0, **kw)
    assert ctl.status[1].mode is Mode.DAMPING
    kw["estimate_valid"] = False
    out = drive(ctl, DT, command=(0.0, 0.4), **kw)
    assert out[0, 1] == 0.4 and "invalid" in ctl.status[1].reason


def test_a_missing_accelerometer_falls_back_when_it_is_the_feedback():
    ctl = controller("acceleration", gains=(0.05, 0.0, 0.0))
    drive(ctl, 1.0, accel=0.3, accel_age=0.0)
    assert ctl.status[1].mode is Mode.DAMPING
    drive(ctl, DT, accel=0.3, accel_age=1.0)
    assert ctl.status[1].mode is Mode.FALLBACK and "tip acceleration: stale" in ctl.status[1].reason


def test_a_schedule_over_load_needs_the_load_estimate():
    sched = parse_schedule({"sections": {s: {"axes": {"load_kg": [0, 1000]}, "raise": {"P": [-0.5, -1.0]},
                                             "lower": {"P": -0.5}} for s in SECTIONS}}, SECTIONS)
    ctl = DampingController(SECTIONS, DT, sched, SupervisorConfig(recovery_hold_s=0.1, recovery_ramp_s=0.1))
    drive(ctl, 0.5)
    assert ctl.status[0].mode is Mode.FALLBACK and "load mass: no sample yet" in ctl.status[0].reason
    drive(ctl, 0.5, load_mass=500.0, load_age=0.0)
    assert ctl.status[0].mode is Mode.DAMPING
    assert ctl.status[0].gains[0] == pytest.approx(-0.75)               # interpolated at 500 kg


def test_recovery_waits_for_the_hold_time_then_ramps_in():
    ctl = controller(gains=(-0.5, 0.0, 0.0), recovery_hold_s=0.3, recovery_ramp_s=0.4, slew_rate=1e3)
    settled(ctl)
    drive(ctl, 0.1, t0=1.0, age=1.0)                                   # a stale spell
    assert ctl.status[1].mode is Mode.FALLBACK and ctl.supervisors[1].faults == 1
    out = drive(ctl, 1.0, t0=1.1)
    t = 1.1 + np.arange(len(out)) * DT
    corr = np.abs(out[:, 1] - 0.5)
    hold = t < 1.1 + 0.3 - DT
    assert np.all(corr[hold] == 0.0)                                    # healthy, but still holding
    first = corr[(t > 1.4) & (t < 1.5)].max()
    later = corr[t > 1.85].max()
    assert 0.0 < first < 0.5 * later                                    # ramped, not switched
    assert ctl.status[1].mode is Mode.DAMPING


def test_zero_command_at_rest_gives_zero_current_despite_sensor_noise():
    ctl = controller(gains=(-0.5, 0.0, 0.002))
    rng = np.random.default_rng(2)
    for i in range(1500):
        p = 100e5 + rng.normal(0, 0.3e5)       # the mean the ringing below swings about
        out = ctl.step(np.zeros(2), np.array([p, p]), np.array([30e5, 30e5]), np.zeros(2),
                       angles=[0.6, 0.6], estimate_age=0.0)
        if i > 600:
            assert np.all(out == 0.0), (i, out)
    assert ctl.status[0].mode is Mode.DAMPING
    # and the same controller does correct a real oscillation of a few bar
    out = drive(ctl, 1.0, t0=3.0, command=(0.0, 0.0))
    assert np.max(np.abs(out[-250:])) > 0.1


def test_open_loop_mode_passes_the_command_through():
    ctl = controller(gains=(-5.0, 0.0, 0.0))
    settled(ctl)
    out = drive(ctl, 0.2, t0=1.0, open_loop=True)
    assert np.all(out[:, 1] == 0.5) and ctl.status[1].mode is Mode.OPEN_LOOP


def test_a_live_override_replaces_the_table_and_clearing_it_restores_it():
    ctl = controller(gains=(-0.5, 0.0, 0.0))
    settled(ctl)
    ctl.set_override("outer_boom", "raise", [-2.0, 0.0, 0.0])
    drive(ctl, 0.5, t0=1.0)
    assert ctl.status[1].gains == pytest.approx([-2.0, 0.0, 0.0])
    assert ctl.status[0].gains == pytest.approx([-0.5, 0.0, 0.0])
    ctl.set_override("outer_boom", "raise", None)
    drive(ctl, 0.5, t0=1.5)
    assert ctl.status[1].gains == pytest.approx([-0.5, 0.0, 0.0])


def test_bad_supervisor_settings_are_refused():
    with pytest.raises(ValueError, match="authority"):
        SupervisorConfig(authority=1.5)


def test_a_frozen_sensor_sends_the_section_to_fallback_and_it_recovers_when_it_moves_again():
    """A raise reading frozen at a fresh timestamp (stale checks pass it) while the valve meters: the
    plausibility check (the machine description's) drops the section to pass-through, names the
    sensor, and the correction comes back once the reading lives again."""
    from hydrodamp_common.config_files import config_dir
    from hydrodamp_common.description import load_machine
    m = load_machine(config_dir() / "crane.yaml")
    sched = constant_schedule(SECTIONS, {s: {"raise": (-0.05, 0.0, 0.0), "lower": (-0.05, 0.0, 0.0)} for s in SECTIONS})
    ctl = DampingController.for_machine(m, DT, sched, SupervisorConfig(recovery_hold_s=0.1, recovery_ramp_s=0.1))
    rng = np.random.default_rng(3)

    def step(i, frozen):
        t = i * DT
        live = ringing(t) + 0.3e5 * rng.standard_normal(2)
        pr = np.array([live[0], 100.0e5 if frozen else live[1]])
        pl = 20e5 + 0.3e5 * rng.standard_normal(2)
        return ctl.step(np.array([0.0, 0.8]), pr, pl, np.zeros(2))
    for i in range(500):
        step(i, False)
    assert ctl.status[1].mode is Mode.DAMPING
    for i in range(500, 800):
        out = step(i, True)
    st = ctl.status[1]
    assert st.mode is Mode.FALLBACK and "outer_boom raise pressure: frozen at 100.00 bar" in st.reason
    assert out[1] == 0.8                                  # pass-through of the lever
    assert ctl.status[0].mode is Mode.DAMPING             # the other section is not touched
    for i in range(800, 1100):
        step(i, False)
    assert ctl.status[1].mode is Mode.DAMPING


def test_the_slew_rate_has_a_floor_so_a_correction_cannot_freeze_open():
    """A slew rate of 0 froze the correction where it was: the valve stayed open with the lever at
    rest and the signal gone. It is refused, and the floor's correction returns to zero within 1 s."""
    with pytest.raises(ValueError, match="slew_rate"):
        SupervisorConfig(slew_rate=0.0)
    from hydrodamp_controller.supervisor import SLEW_RATE_MIN, SectionSupervisor
    sup = SectionSupervisor(SupervisorConfig(authority=0.3, recovery_hold_s=0.0, recovery_ramp_s=0.0), DT)
    for _ in range(200):
        sup.limited(0.3, None)
    assert sup.limited(0.3, None) == pytest.approx(0.3)
    sup.cfg.slew_rate = 0.0                                # even if someone writes the config by hand
    out = [sup.limited(0.0, None) for _ in range(int(0.3 / (SLEW_RATE_MIN * DT)) + 2)]
    assert out[-1] == 0.0 and all(b <= a for a, b in zip(out, out[1:]))


def test_a_cut_of_authority_acts_in_the_same_sample():
    from hydrodamp_controller.supervisor import SectionSupervisor
    sup = SectionSupervisor(SupervisorConfig(authority=0.3, slew_rate=1.0, recovery_hold_s=0.0, recovery_ramp_s=0.0), DT)
    for _ in range(400):
        sup.limited(0.3, None)
    assert sup.limited(0.3, None) == pytest.approx(0.3)
    sup.cfg.authority = 0.05
    assert sup.limited(0.3, None) == pytest.approx(0.05)   # not slewed down at 1 /s over 0.25 s


def test_beyond_the_overlap_the_current_never_steps_more_than_the_hard_limit_per_sample():
    """With the lever at rest a correction must jump the valve's overlap to act and may reverse from
    one metering edge to the other; beyond the edges its current moves by at most METERING_STEP per
    sample, whatever the supervisor allows (here authority 1 and slew 1e6: edge-to-edge slams at
    saturation, 1.8 of full current, without the limit). Removing the correction stays immediate."""
    from hydrodamp_controller.controller import METERING_STEP, metering_distance
    from hydrodamp_controller.valve_command import MeteringMap
    sched = constant_schedule(SECTIONS, {s: {"raise": (-5.0, 0.0, 0.0), "lower": (-5.0, 0.0, 0.0)} for s in SECTIONS})
    maps = [MeteringMap.linear(0.4, 0.9) for _ in SECTIONS]
    ctl = DampingController(SECTIONS, DT, sched, SupervisorConfig(authority=1.0, slew_rate=1e6, recovery_hold_s=0.0,
                                                                  recovery_ramp_s=0.0), deadband=0.0, maps=maps)
    out = []
    for i in range(600):                                   # a square ringing of +-50 bar: reversals every 50 ms
        p = 100e5 + (50e5 if (i // 25) % 2 else -50e5)
        out.append(ctl.step(np.zeros(2), np.array([p, p]), np.array([20e5, 20e5]), np.zeros(2)))
    out = np.array(out)
    z = np.array([metering_distance(maps[1], i) for i in out[:, 1]])
    assert np.abs(np.diff(z)).max() <= METERING_STEP + 1e-12
    assert out[:, 1].max() >= 0.9 and out[:, 1].min() <= -0.9           # it does reach saturation both ways
    assert np.abs(np.diff(out[:, 1])).max() > 0.8                       # the overlap is jumped, edge to edge
    n = ctl.step(np.zeros(2), np.array([p, p]), np.array([20e5, 20e5]), np.array([1.0, 1.0]))   # stale
    assert np.all(n == 0.0)
