"""The tuner never writes a stop worse than the open loop, and scores every stop on where the boom went."""
import dataclasses

import numpy as np

from hydrodamp_tuner.costs import Cost, CostSpec
from hydrodamp_tuner.offline import PointResult
from hydrodamp_tuner.plan import STOP_CREEP_AFTER_S, STOP_FINAL_TOL_DEG, load_plan, with_stop_terms
from hydrodamp_tuner.plan_tuning import no_stop_worse_than_open_loop


def kinds(cost):
    return [s.kind for _, s in cost.terms] if cost.kind == "weighted" else [cost.kind]


def test_every_episode_that_ends_in_a_stop_gets_final_offset_and_creep_terms():
    plan = load_plan("tuning_excavator")
    for ep in plan.episodes:
        if ep.t_release < ep.profile.duration:               # the lever back at zero inside the episode
            assert {"final_offset", "creep"} <= set(kinds(ep.cost)), ep.name
            creep = next(s for _, s in ep.cost.terms if s.kind == "creep")
            assert creep.t1 == ep.t_release + STOP_CREEP_AFTER_S and creep.target == "angle"
        else:                                                 # a motion held to the end: as the plan says
            assert "creep" not in kinds(ep.cost), ep.name
    # a plan that sets its own final_offset keeps it (the excavator's 0.3 deg), no second one
    stop = next(e for e in plan.episodes if e.at_rest)
    assert kinds(stop.cost).count("final_offset") == 1
    # a cost that is not weighted is wrapped, its own term first
    bare = dataclasses.replace(stop, cost=CostSpec("integral_abs", "accelerometer", highpass_hz=0.5))
    wrapped = with_stop_terms(bare)
    assert kinds(wrapped) == ["integral_abs", "final_offset", "creep"]
    assert wrapped.terms[1][1].tolerance == STOP_FINAL_TOL_DEG


def test_the_creep_term_scores_a_sink_after_the_stop_that_the_accelerometer_does_not_see():
    plan = load_plan("tuning_excavator")
    stop = next(e for e in plan.episodes if e.at_rest)
    t = np.arange(0.0, stop.profile.duration, 0.002)
    still = {"accelerometer": np.zeros_like(t), "angle": np.full_like(t, 30.0)}
    sinking = {"accelerometer": np.zeros_like(t),
               "angle": 30.0 - 0.5 * np.clip(t - stop.t_release - 1.0, 0.0, None)}     # 0.5 deg/s, quietly
    cost = Cost(stop.cost, t, {**still, "accelerometer": 0.01 * np.sin(40 * t)}, stop.t_step)
    assert cost(t, sinking) > cost(t, still) + 1.0


def point(ep, gains, cost, j_ol):
    return PointResult(ep, ["P", "D"], np.array(gains, float), cost, j_ol, 10, True)


def test_a_stop_point_no_better_than_the_open_loop_gets_zero_gains_there_and_in_the_motion_before_it():
    plan = load_plan("tuning_excavator")
    stop = next(e for e in plan.episodes if e.direction == "rest_after_raise")
    motion = next(e for e in plan.episodes if e.direction == "raise" and e.load == stop.load
                  and e.angle_deg == stop.angle_deg)
    other = next(e for e in plan.episodes if e.direction == "raise" and e.load != stop.load)
    good_stop = next(e for e in plan.episodes if e.direction == "rest_after_lower")
    results = [point(motion, [-0.1, 0.001], 0.6, 1.0), point(other, [-0.05, 0.0], 0.7, 1.0),
               point(stop, [-0.2, -0.002], 1.3, 1.0), point(good_stop, [-0.1, 0.0], 0.4, 1.0)]
    out = no_stop_worse_than_open_loop(results)
    by = {r.episode.name: r for r in out}
    assert np.all(by[stop.name].gains == 0.0) and by[stop.name].reduction_pct == 0.0
    assert "no better than the open loop" in by[stop.name].note
    assert np.all(by[motion.name].gains == 0.0) and stop.name in by[motion.name].note
    assert np.all(by[other.name].gains == results[1].gains)           # another load: untouched
    assert np.all(by[good_stop.name].gains == results[3].gains)


def test_a_motion_whose_gains_spoil_the_stop_after_it_gets_zero_gains(monkeypatch):
    """The stop behind the damped motion costs more than behind the undamped one: the motion's
    point is zeroed; a stop the motion does not spoil keeps its motion's gains."""
    from hydrodamp_tuner import offline
    from hydrodamp_tuner.plan_tuning import no_motion_spoils_its_stop
    plan = load_plan("tuning_excavator")
    stops = [e for e in plan.episodes if e.direction == "rest_after_raise"][:2]
    motions = [next(e for e in plan.episodes if e.direction == "raise" and e.load == s.load and e.angle_deg == s.angle_deg)
               for s in stops]

    class Behind:                       # J of a stop's gains behind an undamped motion
        def __init__(self, plan, machine, episode, motion):
            assert motion is None
            self.episode = episode

        def __call__(self, gains):
            return 0.5

    monkeypatch.setattr(offline, "EpisodeScorer", Behind)
    results = [point(motions[0], [-0.1, 0.001], 0.6, 1.0), point(motions[1], [-0.1, 0.001], 0.6, 1.0),
               point(stops[0], [-0.1, -0.001], 0.8, 1.0),        # 0.8 behind the damped motion: spoilt
               point(stops[1], [-0.1, -0.001], 0.51, 1.0)]       # within 5 %: kept
    by = {r.episode.name: r for r in no_motion_spoils_its_stop(plan, results, [])}
    assert np.all(by[motions[0].name].gains == 0.0) and "zero gains" in by[motions[0].name].note
    assert by[stops[0].name].cost == 0.5 and np.any(by[stops[0].name].gains)
    assert np.all(by[motions[1].name].gains == results[1].gains) and by[stops[1].name].cost == 0.51
