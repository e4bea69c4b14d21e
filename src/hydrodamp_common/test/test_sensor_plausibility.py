"""sensor_plausibility: a frozen reading and a supply that contradicts its workport are found, a live
noisy one and an ideal one of a boom at rest are not."""
import numpy as np
import pytest

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.sensor_plausibility import PlausibilityConfig, SectionPlausibility, config_for

DT = 0.002
CFG = PlausibilityConfig(resolution_pa=0.12e5, overlap=0.42, saturation=0.87, open_drop_pa=8e5, range_pa=(0.0, 500e5))


def run(check, p_raise, p_lower, current, p_supply=None):
    """The first reason over the samples, with the sample index it came at (None, -1 if none)."""
    for i, (pr, pl, c) in enumerate(zip(p_raise, p_lower, current)):
        why = check.step(pr, pl, c, DT, None if p_supply is None else p_supply[i])
        if why:
            return why, i
    return None, -1


def noisy(level, n, seed=0, sigma=0.3e5, step=0.12e5):
    rng = np.random.default_rng(seed)
    return np.round((level + sigma * rng.standard_normal(n)) / step) * step


def test_a_live_sensor_is_plausible_while_the_valve_meters():
    n = 2000
    why, _ = run(SectionPlausibility(CFG), noisy(120e5, n), noisy(3e5, n, 1), np.full(n, 0.8))
    assert why is None


def test_a_frozen_raise_reading_is_found_within_the_window_while_the_valve_meters():
    n = 1000
    why, i = run(SectionPlausibility(CFG), np.full(n, 100.04e5), noisy(3e5, n, 1), np.full(n, 0.8))
    assert why is not None and "raise pressure: frozen at 100.04 bar" in why and "valve meters" in why
    # 0.25 s of unchanged readings and of metering, not before (the window), not much later
    assert 0.24 <= i * DT <= 0.27


def test_a_frozen_reading_is_found_at_rest_when_the_other_workport_moves():
    n = 1000
    t = np.arange(n) * DT
    lower = 20e5 + 10e5 * np.sin(2 * np.pi * 3.0 * t)          # the other port rings by +/-10 bar
    why, _ = run(SectionPlausibility(CFG), lower, np.full(n, 55.0e5), np.zeros(n))
    assert why is not None and "lower pressure: frozen at 55.00 bar" in why and "raise pressure moved" in why


def test_an_ideal_sensor_of_a_boom_at_rest_is_not_frozen():
    # no noise, no quantisation, valve closed, nothing moving: constant readings are the truth
    n = 3000
    why, _ = run(SectionPlausibility(CFG), np.full(n, 80e5), np.full(n, 2e5), np.zeros(n))
    assert why is None


def test_a_reading_at_its_range_limit_is_clipped_not_frozen():
    n = 1000
    why, _ = run(SectionPlausibility(CFG), noisy(120e5, n), np.zeros(n), np.full(n, 0.8))   # cavitating: reads 0
    assert why is None


def test_the_supply_must_lie_between_its_workport_and_the_open_edges_drop_above_it():
    n = 500
    full = np.full(n, 1.0)
    pr, pl = noisy(150e5, n), noisy(3e5, n, 1)
    assert run(SectionPlausibility(CFG), pr, pl, full, noisy(155e5, n, 2))[0] is None
    why, _ = run(SectionPlausibility(CFG), pr, pl, full, noisy(100e5, n, 2))
    assert why is not None and "supply pressure 100" in why and "below the raise pressure it feeds" in why
    why, _ = run(SectionPlausibility(CFG), pr, pl, full, noisy(250e5, n, 2))
    assert why is not None and "above the raise pressure it feeds" in why and "8.0 bar" in why
    # lowering feeds the lower workport: the supply is compared with that one
    why, _ = run(SectionPlausibility(CFG), pr, noisy(60e5, n, 3), -full, noisy(62e5, n, 2))
    assert why is None


def test_the_settings_come_from_the_description():
    crane = load_machine(config_dir() / "crane.yaml")
    c = config_for(crane, 1)
    assert c.resolution_pa == pytest.approx(0.12e5) and c.overlap == 0.42 and c.saturation == 0.87
    # the pump's 45 l/min across the fully open 28 mm^2 edge: rho / 2 (Q / (c_d A))^2
    q, a = 45 / 60000, 28e-6
    assert c.open_drop_pa == pytest.approx(0.5 * 870 * (q / (0.7 * a)) ** 2)
    with pytest.raises(ValueError, match="window_s"):
        PlausibilityConfig(window_s=0.0)



def test_a_reading_stuck_at_full_scale_is_found_at_rest_too():
    n = 500
    why, i = run(SectionPlausibility(CFG), np.full(n, 500e5), noisy(20e5, n, 1), np.zeros(n))
    assert why is not None and "raise pressure: stuck at full scale (500.0 bar)" in why and 0.24 <= i * DT <= 0.27


def test_a_raise_reading_stuck_at_zero_is_found_only_while_the_valve_feeds_it():
    """A workport behind a counterbalance valve may read zero at rest: no fault. Fed by the valve,
    the raise workport carries the load: zero for the window is a fault. The lower workport of a
    boom the load pulls down reads near tank while fed (the loader's, or an unmeasured one): no fault."""
    n = 1000
    why, _ = run(SectionPlausibility(CFG), np.zeros(n), noisy(20e5, n, 1), np.zeros(n))
    assert why is None
    why, i = run(SectionPlausibility(CFG), np.zeros(n), noisy(20e5, n, 1), np.full(n, 0.6))
    assert why is not None and "raise pressure: stuck at zero" in why and "meters into it" in why
    assert 0.24 <= i * DT <= 0.27
    why, _ = run(SectionPlausibility(CFG), noisy(120e5, n), np.zeros(n), np.full(n, -0.6))
    assert why is None


def test_a_flickering_reading_is_found_and_a_hard_ringing_is_not():
    n = 1000
    t = np.arange(n) * DT
    flicker = np.where(np.arange(n) % 2 == 0, 100e5, 60e5)            # a loose connector, 40 bar apart
    why, i = run(SectionPlausibility(CFG), noisy(20e5, n), flicker, np.zeros(n))
    assert why is not None and "lower pressure: flickers" in why and i * DT < 0.02
    ringing = 100e5 + 50e5 * np.sin(2 * np.pi * 10.0 * t)              # +-50 bar at 10 Hz: 3 bar per sample
    why, _ = run(SectionPlausibility(CFG), ringing, noisy(20e5, n, 1), np.zeros(n))
    assert why is None


def drifting(n, rate_pa_s, start_s=3.0, seed=0):
    t = np.arange(n) * DT
    return noisy(100e5, n, seed) + np.where(t > start_s, rate_pa_s * (t - start_s), 0.0)


def test_a_slow_offset_drift_against_the_other_workport_is_found_with_the_valve_closed():
    cfg = PlausibilityConfig(resolution_pa=0.12e5, overlap=0.42, saturation=0.87, range_pa=(0.0, 500e5),
                             drift_pa=15e5, area_ratio=0.5)
    n = int(30.0 / DT)
    why, i = run(SectionPlausibility(cfg), drifting(n, 2e5), noisy(30e5, n, 1), np.zeros(n))   # 2 bar/s from 3 s
    assert why is not None and "drift apart with the valve closed" in why
    assert 3.0 + 7.5 < i * DT < 3.0 + 9.5             # 15 bar at 2 bar/s, behind the 1 s low-pass
    # without drift, a minute at rest is fine; so is the ringing after a stop (both sides ring, the
    # held load with them, dying out over a second)
    n = int(60.0 / DT)
    why, _ = run(SectionPlausibility(cfg), drifting(n, 0.0), noisy(30e5, n, 1), np.zeros(n))
    assert why is None
    t = np.arange(n) * DT
    ring = 40e5 * np.exp(-t / 1.0) * np.sin(2 * np.pi * 2.5 * t)
    why, _ = run(SectionPlausibility(cfg), noisy(100e5, n) + ring, noisy(30e5, n, 1) - 0.3 * ring, np.zeros(n))
    assert why is None
    # the valve open: the load moves with the motion, nothing is held, nothing checked
    why, _ = run(SectionPlausibility(cfg), drifting(int(30.0 / DT), 2e5), noisy(30e5, int(30.0 / DT), 1),
                 np.full(int(30.0 / DT), 0.6))
    assert why is None or "drift" not in why


def test_a_supply_below_what_damping_needs_is_found():
    m = load_machine(config_dir() / "excavator.yaml")
    cfg = config_for(m, 0)
    assert cfg.supply_min_pa == pytest.approx(0.5 * 25e5)               # half the load-sensing standby
    assert cfg.drift_pa > 0.0                                           # the workports are its chambers
    n = 100
    why, i = run(SectionPlausibility(cfg), noisy(80e5, n), noisy(20e5, n, 1), np.zeros(n), np.full(n, 2e5))
    assert why is not None and "supply pressure 2.0 bar below the 12.5 bar damping needs" in why and i == 0
    crane = load_machine(config_dir() / "crane.yaml")
    assert config_for(crane, 0).drift_pa == 0.0                          # behind counterbalance valves: no check


def test_a_reading_found_stuck_stays_suspect_until_it_moves_again():
    """Found stuck at zero while the valve fed the raise workport, the reading stays a fault once the
    fallback has closed the valve (the condition that showed it is gone, the sensor is not mended:
    released, a correction on it moved the boom 0.5 deg at rest in bench/fault_matrix.py), and is
    plausible again once it moves."""
    check = SectionPlausibility(CFG)
    n = 300
    why, _ = run(check, np.zeros(n), noisy(20e5, n, 1), np.full(n, 0.6))
    assert why is not None and "stuck at zero" in why
    why, _ = run(check, np.zeros(n), noisy(20e5, n, 2), np.zeros(n))            # the valve closed: still stuck
    assert why is not None and "until it moves again" in why
    why, _ = run(check, noisy(80e5, n, 3), noisy(20e5, n, 4), np.zeros(n))       # alive again
    assert why is None


def test_a_jump_onto_a_range_limit_is_a_fault_at_once():
    """A held 70 bar falling to zero in one 2 ms sample is a broken wire, not a pressure: found in
    that sample, at rest too (given the window, a correction on it lifted the boom 0.5 deg)."""
    n = 200
    p = noisy(70e5, n)
    p[100:] = 0.0
    why, i = run(SectionPlausibility(CFG), p, noisy(20e5, n, 1), np.zeros(n))
    assert why is not None and "jumped from" in why and "to zero" in why and i == 100
    ramp = np.linspace(70e5, 0.0, 400)                     # a chamber emptying over 0.8 s: no fault
    why, _ = run(SectionPlausibility(CFG), ramp, noisy(20e5, 400, 1), np.zeros(400))
    assert why is None


def test_a_live_reading_that_freezes_with_the_boom_at_rest_is_found():
    """At rest the noise is all that moves a reading: one that stops moving after it moved a few
    hundred times a second is frozen; a minute of a live one at rest is not, nor an ideal one."""
    n = int(4.0 / DT)
    raise_ = noisy(80e5, n)
    raise_[n // 2:] = raise_[n // 2]                    # the ADC sticks at 2 s
    why, i = run(SectionPlausibility(CFG), raise_, noisy(20e5, n, 1), np.zeros(n))
    assert why is not None and "raise pressure: frozen at" in why and "times a second before" in why
    assert 2.0 + 0.24 <= i * DT <= 2.0 + 0.3
    n = int(60.0 / DT)
    assert run(SectionPlausibility(CFG), noisy(80e5, n), noisy(20e5, n, 1), np.zeros(n))[0] is None


def test_a_quiet_sensor_does_not_arm_the_frozen_at_rest_check():
    # noise a third of the step: it rarely moves, a pause of a second is no fault
    n = int(30.0 / DT)
    why, _ = run(SectionPlausibility(CFG), noisy(80e5, n, sigma=0.04e5), noisy(20e5, n, 1), np.zeros(n))
    assert why is None


def test_a_workport_that_cavitates_while_the_valve_meters_is_not_frozen():
    n = int(3.0 / DT)
    # the load overruns the lowering: the lower workport falls over 0.2 s onto the floor and stays
    # there, clipped (no noise below it)
    t = np.arange(n) * DT
    lower = np.clip(noisy(20e5, n, 1) - 25e5 * np.clip((t - 1.0) / 0.2, 0.0, 1.0), 0.0, None)
    why, _ = run(SectionPlausibility(CFG), noisy(120e5, n), lower, np.full(n, 0.8))
    assert why is None


def trapped_cfg():
    return PlausibilityConfig(resolution_pa=0.12e5, overlap=0.42, saturation=0.87, range_pa=(0.0, 500e5),
                              drift_pa=15e5, area_ratio=0.5)


def test_a_trapped_chamber_that_falls_onto_zero_with_the_valve_closed_is_found_at_once():
    n = 1000
    raise_ = noisy(11.8e5, n)
    raise_[500:] = 0.0
    why, i = run(SectionPlausibility(trapped_cfg()), raise_, noisy(240e5, n, 1), np.zeros(n))
    assert why is not None and "jumped from" in why and "to zero" in why and i == 500
    # without trapped chambers (a counterbalance valve's, say) such a fall is no fault at once
    why, i = run(SectionPlausibility(CFG), raise_, noisy(240e5, n, 1), np.zeros(n))
    assert why is None or i > 500 + 0.24 / DT


def test_the_held_load_settles_again_after_another_fault():
    """A fault at rest does not leave the held load's reference on faulty readings: after a second
    of a sensor at full scale the pair is plausible again once the reading is back."""
    n = int(12.0 / DT)
    raise_ = noisy(100e5, n)
    raise_[int(1.5 / DT):int(3.0 / DT)] = 500e5             # during the held load's settling
    check = SectionPlausibility(trapped_cfg())
    reasons = [check.step(pr, pl, 0.0, DT) for pr, pl in zip(raise_, noisy(30e5, n, 1))]
    assert reasons[int(1.6 / DT)] is not None and "full scale" in reasons[int(1.6 / DT)]
    assert all(r is None for r in reasons[int(3.5 / DT):]), next(r for r in reasons[int(3.5 / DT):] if r)
