"""A schedule between its points: the conditions it is checked on, and a check that can fail."""
import math
from dataclasses import replace

import numpy as np

from hydrodamp_common.config_files import config_dir
from hydrodamp_controller.gain_schedule import constant_schedule, load_schedule
from hydrodamp_tuner.between_points import between_episodes, check_between, midpoints
from hydrodamp_tuner.plan import load_plan

PLAN = load_plan("tuning_excavator")


def test_midpoints_lie_between_neighbours():
    assert midpoints([500.0, 0.0, 250.0, 250.0]) == [0.0, 125.0, 250.0, 375.0, 500.0]
    assert midpoints([35.0]) == [35.0]


def test_the_conditions_are_between_the_tuned_points_and_start_there():
    eps = between_episodes(PLAN)
    tuned = {(e.direction, e.current, e.load, e.angle_deg) for e in PLAN.episodes}
    assert eps and not tuned & {(e.direction, e.current, e.load, e.angle_deg) for e in eps}
    assert len({e.name for e in eps}) == len(eps)
    # 0/250/500 kg x 25/45 deg: 5 x 3 conditions less the 6 tuned, per table
    tables = {(e.direction, e.current) for e in PLAN.episodes}
    assert len(eps) == 9 * len(tables)
    for e in eps:
        assert e.profile.load == e.load
        assert math.degrees(e.profile.initial_angles[e.section]) == e.angle_deg
        assert any(e.cost == p.cost for p in PLAN.episodes if p.direction == e.direction)   # the nearest point's


def test_random_conditions_stay_within_the_plan_and_repeat_with_the_seed():
    a = [e for e in between_episodes(PLAN, n_random=3, seed=4) if e.name.endswith("_random")]
    b = [e for e in between_episodes(PLAN, n_random=3, seed=4) if e.name.endswith("_random")]
    assert [e.name for e in a] == [e.name for e in b] and len(a) == 3 * len({(e.direction, e.current) for e in PLAN.episodes})
    assert all(0.0 <= e.load <= 500.0 and 25.0 <= e.angle_deg <= 45.0 for e in a)


def test_the_shipped_stops_hold_between_the_points_and_a_bad_schedule_is_caught():
    """The excavator's rest tables damp every stop between their points (the check passes); the same
    gains with the pressure feedback's sign turned ring more than the open loop there (it fails)."""
    stops = replace(PLAN, episodes=tuple(e for e in PLAN.episodes if e.at_rest and e.angle_deg == 25.0))
    shipped = load_schedule(config_dir() / "gain_schedule_excavator.yaml", ["boom"])
    good = check_between(stops, shipped)
    assert not good.failing and good.counted(good.worst) > 30.0
    turned = constant_schedule(["boom"], {"boom": {t: (0.1, 0.0, 0.0015) for t in ("raise", "lower", "rest_after_raise",
                                                                                     "rest_after_lower")}})
    bad = check_between(stops, turned)
    assert bad.failing and bad.counted(bad.worst) < 0.0
    assert np.isfinite([ev.cost for ev in bad.evaluations]).all()


def test_a_written_schedule_that_fails_between_its_points_is_moved_aside(tmp_path, capsys):
    """``tuner offline --check-between``: the shipped rest tables stay where they were written; the
    turned ones are moved to <name>.refused.yaml, nothing lost, and the reason is said."""
    from hydrodamp_tuner.cli import check_written
    stops = replace(PLAN, episodes=tuple(e for e in PLAN.episodes if e.at_rest and e.angle_deg == 25.0))
    good = tmp_path / "good.yaml"
    good.write_text((config_dir() / "gain_schedule_excavator.yaml").read_text())
    assert check_written(stops, good, ["boom"], 0) and good.exists()
    bad = tmp_path / "bad.yaml"
    turned = constant_schedule(["boom"], {"boom": {t: (0.1, 0.0, 0.0015) for t in ("rest_after_raise", "rest_after_lower")}})
    bad.write_text(turned.to_yaml())
    assert not check_written(stops, bad, ["boom"], 0)
    assert not bad.exists() and (tmp_path / "bad.refused.yaml").read_text() == turned.to_yaml()
    assert "refused: the schedule is worse than the open loop" in capsys.readouterr().err
