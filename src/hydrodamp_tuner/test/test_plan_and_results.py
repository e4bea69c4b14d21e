"""Tuning plans are checked with clear errors; results become a schedule the controller loads."""
import math

import numpy as np
import pytest
import yaml

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_controller.gain_schedule import load_schedule, parse_schedule
from hydrodamp_tuner.offline import PointResult
from hydrodamp_tuner.plan import load_plan
from hydrodamp_tuner.results import results_from_schedule, schedule_from_results, write_history, write_schedule

PLAN = config_dir() / "tuning_crane.yaml"


def write_plan(tmp_path, **changes):
    d = yaml.safe_load(PLAN.read_text())
    for k, v in changes.items():
        if v is None:
            d.pop(k)
        else:
            d[k] = v
    p = tmp_path / "plan.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def test_a_plan_extends_another_and_overrides_its_keys():
    base, ee = load_plan(PLAN), load_plan("tuning_crane_energy_efficient")
    assert (base.machine, ee.machine) == ("crane", "crane_energy_efficient")
    assert [e.name for e in ee.episodes] == [e.name for e in base.episodes]
    assert ee.gains == base.gains and ee.delay_samples == base.delay_samples


def test_the_loader_plan_tunes_raise_only_and_writes_it_to_both_tables():
    plan = load_plan("tuning_wheel_loader")
    assert plan.directions == ("raise",) and {e.direction for e in plan.episodes} == {"raise"}
    assert [e.load for e in plan.episodes] == [0.0, 2250.0, 4500.0]
    assert plan.episodes[0].cost.target == "accelerometer.cab" and "boom" in plan.angle_hold
    results = [PointResult(e, ["P", "D"], np.array([-0.01 * (i + 1), 0.001]), 1.0, 2.0, 10, True)
               for i, e in enumerate(plan.episodes)]
    sched = schedule_from_results(plan, ["boom"], "wheel_loader", results)
    for d in ("raise", "lower"):
        t = sched.tables["boom"][d]
        assert t.values[:, 0].tolist() == pytest.approx([-0.01, -0.02, -0.03])
    assert len(sched.tuning["points"]) == 3 and sched.angle_hold == plan.angle_hold
    again = parse_schedule(yaml.safe_load(sched.to_yaml()), ["boom"])
    assert again.angle_hold["boom"].limit == pytest.approx(0.15)


def test_the_loader_modes_are_three_plans_and_three_shipped_schedules():
    comfort, transport = load_plan("tuning_wheel_loader"), load_plan("tuning_wheel_loader_transport")
    accel = load_plan("tuning_wheel_loader_accel")
    assert {e.cost.target for e in comfort.episodes} == {"accelerometer.cab"}
    assert {e.cost.target for e in transport.episodes} == {"accelerometer.bucket"}
    assert {e.cost.target for e in accel.episodes} == {"accelerometer.cab"}
    for name, plan, target, feedback in (("gain_schedule_wheel_loader", comfort, "accelerometer.cab", "raise_pressure"),
                                         ("gain_schedule_wheel_loader_transport", transport, "accelerometer.bucket",
                                          "raise_pressure"),
                                         ("gain_schedule_wheel_loader_accel", accel, "accelerometer.cab", "acceleration")):
        sched = load_schedule(resolve_config(name), ["boom"])
        assert sched.feedback == plan.feedback == feedback and "boom" in sched.angle_hold
        assert sched.tuning["cost"]["targets"] == [target]
        assert all(p["tuned"] for p in sched.tuning["points"])
        assert (sched.lp_cutoff_hz, sched.valve_overlap, sched.lowering_balance) == \
            (plan.lp_cutoff_hz, plan.valve_overlap, plan.lowering_balance)
        assert sched.angle_hold["boom"] == plan.angle_hold["boom"]
    assert transport.lp_cutoff_hz == 2.0 and accel.lp_cutoff_hz == 5.0 and comfort.lp_cutoff_hz is None
    assert accel.lowering_balance is not None and transport.lowering_balance is None is comfort.lowering_balance
    assert [b.name for b in accel.gains] == ["P", "I", "D"]           # I*: the cab's velocity


def test_shipped_plan_covers_every_grid_point():
    plan = load_plan(PLAN)
    keys = {(e.direction, e.load, e.angle_deg, e.current) for e in plan.episodes}
    grid = len(plan.axes["load_kg"]) * len(plan.axes["angle_deg"])
    # both motions over the lever axis too; both stops (rest tables) have no lever axis
    assert len(keys) == len(plan.episodes) == 2 * grid * len(plan.axes["current"]) + 2 * grid
    assert {e.direction for e in plan.episodes} == {"raise", "lower", "rest_after_raise", "rest_after_lower"}
    for e in plan.episodes:
        assert math.degrees(e.profile.initial_angles[e.section]) == pytest.approx(e.angle_deg)
        assert e.profile.load == e.load
        assert e.t_step == 0.3
        levers = e.profile.commands[e.section][:, 1]
        sign = 1.0 if e.direction.endswith("raise") else -1.0
        if e.at_rest:           # a motion at full lever, then the lever released: the stop
            assert levers[-2:] == pytest.approx([sign, 0.0]) and e.t_release == pytest.approx(1.3)
        else:                   # scaled to the point
            assert levers[-1] == pytest.approx(sign * e.current)
    assert [b.name for b in plan.gains] == ["P", "D"] and all(b.start == 0.0 for b in plan.gains)
    assert [b.scale for b in plan.gains] == [0.01, 0.0005]        # the second, fine search


@pytest.mark.parametrize("change, key, reason", [
    ({"section": "stick"}, "section", "must be a section"),
    ({"gains": {"P": {"lower": 1.0, "upper": -1.0}}}, "gains.P", "lower must be below upper"),
    ({"gains": {"K": {"lower": 0, "upper": 1}}}, "gains.K", "unknown key; allowed here: D, I, P"),
    ({"gains": {"P": {"lower": -1, "upper": 1, "scale": 0}}}, "gains.P.scale", "must be a number"),
    ({"gains": {"P": {"lower": -1, "upper": 1, "step": 0.1}}}, "gains.P.step", "unknown key"),
    ({"cost": {"kind": "rms"}}, "cost.kind", "must be one of"),
    ({"cost": {"kind": "integral_abs", "target": "strain"}}, "cost.target", "must be one of"),
    ({"stop_grid": {"K": 3}}, "stop_grid.K", "must be a tuned gain"),
    ({"stop_grid": {"P": 0}}, "stop_grid.P", "whole number of halvings"),
    ({"stop_grid": [5, 3]}, "stop_grid", "must be a mapping"),
    ({"cost": {"kind": "creep", "target": "angle", "tolerance": -0.1}}, "cost.tolerance", "non-negative number"),
    ({"axes": {"load_kg": [500, 0]}}, "axes.load_kg", "strictly increasing"),
    ({"axes": {"load_kg": [0], "boom_deg": [1]}}, "axes.boom_deg", "unknown axis"),
    ({"extremum_seeking": {"phi": 2.0}}, "extremum_seeking", "unit circle"),
    ({"extremum_seeking": {"speed": 2.0}}, "extremum_seeking.speed", "unknown key; allowed here:"),
    ({"iterations": {"max": 0}}, "iterations.max", "must be a number"),
    ({"colour": "red"}, "colour", "unknown key"),
    ({"on_flagged": "ignore"}, "on_flagged", "must be 'safe'"),
    ({"axes": {"load_kg": [0], "current": [0.0, 1.0]}}, "axes.current", "must lie in (0, 1]"),
    ({"lp_cutoff_hz": 0.5}, "lp_cutoff_hz", "must be a number in [1, 200]"),     # below the plan's 1 Hz high-pass
    ({"lp_cutoff_hz": 1.0}, "lp_cutoff_hz", "must lie above hp_cutoff_hz"),
    ({"valve_overlap": 0.6}, "valve_overlap", "must be a number in [0, 0.49]"),
    ({"lowering_balance": {"area_ratio": 0.8, "margin_bar": 20}}, "lowering_balance", "give valve_overlap too"),
    ({"valve_overlap": 0.05, "lowering_balance": {"area_ratio": 0.0, "margin_bar": 20}}, "lowering_balance.area_ratio",
     "must be a number in [0.05, 20]"),
])
def test_bad_plans_are_refused_with_key_and_reason(tmp_path, change, key, reason):
    with pytest.raises(ConfigError) as e:
        load_plan(write_plan(tmp_path, **change))
    assert e.value.key == key and reason in e.value.reason and "plan.yaml" in str(e.value)


def test_a_missing_episode_is_named(tmp_path):
    d = yaml.safe_load(PLAN.read_text())
    del d["episodes"]["lower_130"]
    p = tmp_path / "plan.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(ConfigError, match="no episode for lower at angle_deg 130"):
        load_plan(p)


def test_results_round_trip_through_the_controllers_loader(tmp_path):
    plan = load_plan(PLAN)
    machine = load_machine(resolve_config(plan.machine))
    results = []
    for i, ep in enumerate(plan.episodes[:-1]):      # the last point "interrupted": not tuned
        results.append(PointResult(ep, ["P", "D"], np.array([-0.01 * (i + 1), 1e-4 * i]), 0.5 + i, 1.0 + i, 40 + i, i % 2 == 0))
    sched = schedule_from_results(plan, machine.section_names, machine.name, results)
    path = tmp_path / "schedule.yaml"
    write_schedule(path, sched, "# test\n")
    loaded = load_schedule(path, machine.section_names)
    for r in results:
        ep = r.episode
        point = np.array([ep.load, 0.0, 0.0, ep.current, math.radians(ep.angle_deg)])
        gains, inside = loaded.tables[ep.section][ep.direction].lookup(point)
        assert inside
        assert gains == pytest.approx([r.gains[0], 0.0, r.gains[1]])
    gains, _ = loaded.tables["main_boom"]["raise"].lookup(np.array([500.0, 0, 0, 1, 1.5]))
    assert gains == (0.0, 0.0, 0.0)
    # what `tuner offline --keep` reads back: every tuned point, its gains as written
    kept = {r.episode.name: r for r in results_from_schedule(plan, loaded)}
    assert set(kept) == {r.episode.name for r in results}
    for r in results:
        assert kept[r.episode.name].gains == pytest.approx(r.gains) and kept[r.episode.name].cost == pytest.approx(r.cost)
    recs = loaded.tuning["points"]
    assert len(recs) == len(plan.episodes)
    missing = [r for r in recs if not r["tuned"]]
    assert [m["episode"] for m in missing] == [plan.episodes[-1].name]
    first = next(r for r in recs if r["episode"] == results[0].episode.name)
    assert first["cost"] == 0.5 and first["open_loop_cost"] == 1.0 and first["reduction_pct"] == 50.0
    assert first["iterations"] == 40 and first["converged"] is True
    write_history(tmp_path / "h.csv", results[0])
    assert (tmp_path / "h.csv").read_text().splitlines()[0] == "k,P,D,cost_normalised,P_estimate,D_estimate"
