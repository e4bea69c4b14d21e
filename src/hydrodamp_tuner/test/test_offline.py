"""The in-process backend on the simulated crane: the cost falls from the open loop's."""
from dataclasses import replace

import numpy as np
import pytest

from hydrodamp_common.config_files import config_dir
from hydrodamp_tuner.offline import FINE_SUFFIX, GRID_SUFFIX
from hydrodamp_tuner.plan import load_plan
from hydrodamp_tuner.plan_tuning import tune_plan


def test_extremum_seeking_damps_the_raise_from_zero_gains():
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    plan = replace(plan, max_iterations=20, min_iterations=20)
    ep = next(e for e in plan.episodes if e.name == "raise_100_100pct_500kg")
    # the seeker's speed, on the plan's vibration with lost travel free up to 5 %: the shipped plan's
    # 1 % (kept for the stop that follows a motion) leaves it 9 % after 20 episodes, 18 % after 88
    (w_vib, vib), (w_travel, travel) = ep.cost.terms
    ep = replace(ep, cost=replace(ep.cost, terms=[(w_vib, vib), (10.0, replace(travel, tolerance=0.05))]))
    seen = []
    (r,) = tune_plan(plan, episodes=[ep], progress=lambda *a: seen.append(a))
    assert not r.error
    assert r.history[0].gains[0] > 0.0 or r.history[0].gains[1] > 0.0   # dithered away from zero at once
    assert r.cost < 0.8 * r.open_loop_cost              # tip vibration down by a fifth in 20 episodes
    assert r.gains[0] < 0.0                             # less flow while the raise pressure rises
    # iteration 0 (open loop) and 1..20 of the linear search, then of the fine one (the plan's scales)
    for name in (ep.name, ep.name + FINE_SUFFIX):
        steps = [a[1] for a in seen if a[0] == name]
        assert steps == list(range(21)), name
    assert np.all([b.lower <= g <= b.upper for it in r.history for g, b in zip(it.gains, plan.gains)])


class _StaticScorer:
    """A scheduling point whose cost is a known function of the gains (no simulation)."""

    def __init__(self, cost):
        self.cost, self.open_loop_cost = cost, 1.0
        self.zero_cost = self.open_loop_cost

    def __call__(self, gains):
        return float(self.cost(np.asarray(gains, float)))


def _tune_static(monkeypatch, cost, incumbent=None, max_iterations=0, stop=False, stop_grid=None):
    import hydrodamp_tuner.offline as offline
    monkeypatch.setattr(offline, "EpisodeScorer", lambda plan, machine, episode, motion=None: _StaticScorer(cost))
    monkeypatch.setattr(offline, "stability_record", lambda *a: {"flagged": False})
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    if max_iterations:
        plan = replace(plan, max_iterations=max_iterations, min_iterations=max_iterations)
    if stop_grid is not None:
        plan = replace(plan, stop_grid=stop_grid)
    ep = next(e for e in plan.episodes if e.at_rest == stop)
    return offline.tune_point(plan, ep, incumbent=incumbent)


def _far_optimum(g):
    # a narrow optimum far from the zero start: a short search does not reach it
    return 1.0 - 0.8 * np.exp(-((g[0] + 0.15) / 0.01) ** 2 - ((g[1] - 0.003) / 0.0003) ** 2)


def test_a_point_tuned_again_keeps_the_schedules_gains_when_the_search_ends_worse(monkeypatch):
    old = np.array([-0.15, 0.003])
    r = _tune_static(monkeypatch, _far_optimum, incumbent=old, max_iterations=10)
    assert r.gains == pytest.approx(old) and r.cost == pytest.approx(0.2)
    assert "kept schedule's gains scored better" in r.note
    r = _tune_static(monkeypatch, _far_optimum, max_iterations=10)            # without them: the search's
    assert r.cost > 0.9 and "kept" not in r.note


def test_a_point_tuned_again_takes_the_search_when_it_beats_the_schedules_gains(monkeypatch):
    near = lambda g: 1.0 - 0.6 * np.exp(-((g[0] + 0.006) / 0.004) ** 2 - (g[1] / 0.001) ** 2)  # noqa: E731
    old = np.array([0.1, -0.002])                                          # on the plateau: J = 1
    r = _tune_static(monkeypatch, near, incumbent=old)
    assert r.cost < 0.45 and abs(r.gains[0] + 0.006) < 0.002 and "kept" not in r.note


def test_the_fine_search_wins_a_narrow_optimum_near_zero(monkeypatch):
    r = _tune_static(monkeypatch, lambda g: 1.0 - 0.6 * np.exp(-((g[0] + 0.006) / 0.004) ** 2 - (g[1] / 0.001) ** 2))
    assert r.cost < 0.45 and abs(r.gains[0] + 0.006) < 0.002
    assert "fine search" in r.note and "won" in r.note


def test_the_linear_search_wins_behind_a_plateau(monkeypatch):
    # flat within |P*| < 0.03 (the saturated valve at full lever), a broad optimum at P* = -0.1
    def cost(g):
        p = min(g[0] + 0.03, 0.0)
        return 1.0 - 0.7 * min(1.0, (p / 0.07) ** 2) + 30.0 * min(0.0, g[0] + 0.1) ** 2 + (g[1] / 0.004) ** 2
    r = _tune_static(monkeypatch, cost)
    assert r.cost < 0.4 and "fine search" not in r.note


def test_convergence_is_measured_in_the_searchs_own_units():
    from hydrodamp_tuner.extremum_seeking import GainBounds
    from hydrodamp_tuner.offline import Iteration, converged
    # the estimate creeps from 0 to -0.001 over the window: 0.5 % of the half-range, but a tenth of
    # the fine search's scale (0.027 in its asinh units)
    hist = [Iteration(k, np.zeros(1), 1.0, np.array([-0.001 * k / 20])) for k in range(21)]
    assert converged(hist, 20, 0.01, [GainBounds("P", -0.2, 0.2)])
    assert not converged(hist, 20, 0.01, [GainBounds("P", -0.2, 0.2, scale=0.01)])
    assert not converged(hist[:20], 20, 0.01, [GainBounds("P", -0.2, 0.2)])     # window not full yet


def test_the_progress_bar_shows_a_points_running_search_only():
    import io
    from types import SimpleNamespace

    from hydrodamp_tuner.cli import ProgressBar
    bar = ProgressBar(2, 150, out=io.StringIO())
    bar.update("raise_100_80pct_0kg", 150, 150, 1.0)
    bar.update("raise_100_100pct_0kg", 10, 150, 0.6)
    bar.update("raise_100_80pct_0kg" + FINE_SUFFIX, 3, 150, 0.7)   # its second search began
    assert set(bar.current) == {"raise_100_100pct_0kg", "raise_100_80pct_0kg" + FINE_SUFFIX}
    bar.finished(SimpleNamespace(episode=SimpleNamespace(name="raise_100_80pct_0kg"), error=None,
                                 reduction_pct=74.0, iterations=80, converged=True))
    assert set(bar.current) == {"raise_100_100pct_0kg"}
    assert "point 1/2 raise_100_80pct_0kg: J 74 % below open loop, 80 iterations" in bar.out.getvalue()
    bar.update("raise_100_100pct_0kg" + FINE_SUFFIX, 5, 150, 0.7)
    bar.update("raise_100_100pct_0kg" + GRID_SUFFIX, 1, 76, 0.9)      # a stop's grid: both searches done
    assert set(bar.current) == {"raise_100_100pct_0kg" + GRID_SUFFIX}


def test_stop_points_are_tuned_behind_the_moving_tables_the_moving_points_made(monkeypatch):
    """The controller runs the moving tables during the motion and the rest tables after it: a stop
    point's episodes must run both, the moving ones from this run's (or the kept) moving results."""
    import hydrodamp_tuner.offline as offline
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    moving = next(e for e in plan.episodes if e.name == "raise_100_100pct_0kg")
    stop = next(e for e in plan.episodes if e.name == "stop_after_raise_100_0kg")
    calls = []

    def fake(plan_, ep, progress=None, motion=None, incumbent=None):
        calls.append((ep.name, motion))
        g = np.array([-0.05, 0.001]) if not ep.at_rest else np.zeros(2)
        return offline.PointResult(ep, ["P", "D"], g, 0.5, 1.0, 1, True)
    monkeypatch.setattr(offline, "tune_point", fake)
    out = tune_plan(plan, episodes=[stop, moving])
    assert [r.episode.name for r in out] == [stop.name, moving.name]          # the plan's order
    assert [c[0] for c in calls] == [moving.name, stop.name]                  # moving first
    assert calls[0][1] is None
    motion = calls[1][1]
    assert set(motion) == {"raise", "lower"}
    pt = np.array([0.0, 0.0, 0.0, 1.0, np.radians(100.0)])
    assert motion["raise"].lookup(pt)[0] == pytest.approx((-0.05, 0.0, 0.001))


def test_a_stop_episode_runs_the_motion_tables_and_is_judged_against_the_open_loop():
    from hydrodamp_common.description import load_machine
    from hydrodamp_controller.gain_schedule import GainTable
    from hydrodamp_tuner.offline import EpisodeScorer, point_schedule
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    machine = load_machine(config_dir() / "crane.yaml")
    stop = next(e for e in plan.episodes if e.name == "stop_after_raise_100_0kg")
    # strong moving gains: they bleed the second's raise, the rest gains (zero) cannot undo it
    strong = {d: GainTable((), [], np.array([-0.2, 0.0, 0.0])) for d in ("raise", "lower")}
    sched = point_schedule(plan, machine.section_names, stop.section, [0.01, 0.0], at_rest=True, motion=strong)
    assert sched.tables[stop.section]["raise"] is strong["raise"]
    assert sched.tables[stop.section]["rest_after_raise"].lookup(np.zeros(5))[0] == pytest.approx((0.01, 0.0, 0.0))
    plain = EpisodeScorer(plan, machine, stop)
    behind = EpisodeScorer(plan, machine, stop, strong)
    assert behind.open_loop_cost == pytest.approx(plain.open_loop_cost)       # the same reference: the open loop
    assert plain.zero_cost == plain.open_loop_cost
    assert behind.zero_cost > 1.05 * behind.open_loop_cost                    # the bled motion ends elsewhere


def test_tuner_offline_keep_hands_a_re_tuned_points_old_gains_to_its_search(monkeypatch, tmp_path):
    """``--keep S --points P``: the points P leaves out keep S's results, the points P tunes again
    get S's gains there as a candidate (tune_point's ``incumbent``)."""
    import hydrodamp_tuner.cli as cli
    from hydrodamp_common.config_files import resolve_config
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_tuner.results import results_from_schedule
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    shipped = {r.episode.name: r.gains for r in results_from_schedule(plan, load_schedule(resolve_config("gain_schedule_crane")))}
    seen = {}

    def fake(plan_, executor, progress, on_result, eps, kept, incumbents):
        seen.update(eps=[e.name for e in eps], kept={r.episode.name for r in kept}, incumbents=incumbents)
        return []
    monkeypatch.setattr(cli, "tune_plan", fake)
    cli.main(["offline", "tuning_crane", "--points", "^stop_after_raise_130", "--keep", "gain_schedule_crane",
              "--out", str(tmp_path), "--jobs", "1"])
    assert seen["eps"] == [n for n in shipped if n.startswith("stop_after_raise_130")] and len(seen["eps"]) == 3
    assert set(seen["incumbents"]) == set(seen["eps"])
    for name in seen["eps"]:
        assert seen["incumbents"][name] == pytest.approx(shipped[name]) and name not in seen["kept"]
    assert seen["kept"] == set(shipped) - set(seen["eps"])


def test_tuner_offline_writes_what_tune_plan_made_of_the_points_not_their_raw_ends(monkeypatch, tmp_path):
    """The points are saved as each search ends (an interrupt keeps them); once all have run, the
    schedule written is tune_plan's result, in which a stop no better than the open loop was zeroed
    with the motion before it. The CLI once kept the raw ends: the shipped crane schedule held a
    stop 3 % worse than the open loop by its own tuning record."""
    import hydrodamp_tuner.cli as cli
    import hydrodamp_tuner.offline as offline
    from hydrodamp_controller.gain_schedule import load_schedule
    from hydrodamp_tuner.plan_tuning import no_stop_worse_than_open_loop
    from hydrodamp_tuner.results import results_from_schedule
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    names = ("raise_100_100pct_500kg", "stop_after_raise_100_500kg")

    def fake(plan_, executor, progress, on_result, eps, kept, incumbents):
        raw = [offline.PointResult(e, ["P", "D"], np.array([-0.05, 0.001]), 1.55 if e.at_rest else 0.8, 1.5 if e.at_rest else 1.0,
                                   10, True) for e in eps]
        for r in raw:
            on_result(r)
        return no_stop_worse_than_open_loop(raw)
    monkeypatch.setattr(cli, "tune_plan", fake)
    monkeypatch.setattr(cli, "plot_history", lambda *a, **k: None)
    monkeypatch.setattr(cli, "_response_plot", lambda *a, **k: None)
    assert cli.main(["offline", "tuning_crane", "--points", "^(" + "|".join(names) + ")$", "--out", str(tmp_path),
                     "--jobs", "1"]) == 0
    written = {r.episode.name: r for r in results_from_schedule(plan, load_schedule(tmp_path / "schedule.yaml"))}
    for name in names:
        assert np.all(written[name].gains == 0.0), (name, written[name].gains)
    assert written["stop_after_raise_100_500kg"].cost == pytest.approx(1.5)      # the open loop's, not 1.55


def test_the_halving_grid_is_fine_near_zero_and_leaves_zero_gains_out():
    from hydrodamp_tuner.extremum_seeking import GainBounds
    from hydrodamp_tuner.offline import halving_grid
    grid = halving_grid([GainBounds("P", -0.2, 0.2), GainBounds("D", -0.004, 0.004)], {"P": 3, "D": 1})
    ps = sorted({float(g[0]) for g in grid})
    assert ps == pytest.approx([-0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2])
    assert sorted({float(g[1]) for g in grid}) == pytest.approx([-0.004, 0.0, 0.004])
    assert len(grid) == 7 * 3 - 1 and not any(np.all(g == 0.0) for g in grid)


def test_a_stop_point_keeps_its_grids_best_when_the_searches_end_worse(monkeypatch):
    # at P* = -0.1, D* = 0.002 (both on the grid) a narrow optimum a 10-episode search does not reach
    def cost(g):
        return 1.0 - 0.7 * np.exp(-((g[0] + 0.1) / 0.01) ** 2 - ((g[1] - 0.002) / 0.0003) ** 2)
    r = _tune_static(monkeypatch, cost, max_iterations=10, stop=True, stop_grid={"P": 5, "D": 3})
    assert r.gains == pytest.approx([-0.1, 0.002]) and r.cost == pytest.approx(0.3)
    assert "stop grid's best (of 76)" in r.note
    assert _tune_static(monkeypatch, cost, max_iterations=10, stop=True, stop_grid={}).cost > 0.9   # no grid
    # a moving point does not run the stop grid
    assert _tune_static(monkeypatch, cost, max_iterations=10, stop=False, stop_grid={"P": 5, "D": 3}).cost > 0.9


def test_a_flagged_stop_falls_back_to_the_best_passing_gains_even_above_the_open_loops_cost(monkeypatch):
    """Behind its moving tables a stop with zero rest gains can ring more than open loop (J_zero 1.3 x):
    passing gains that ring 1.05 x still beat them. The search's best candidates all sit where the
    check flags them; the best backed off to half passes."""
    import hydrodamp_tuner.offline as offline

    def cost(g):
        return 1.3 - 0.25 * min(abs(g[0]), 0.1) / 0.1 - 1.0 * max(0.0, abs(g[0]) - 0.1) + 1e4 * g[1] ** 2
    scorer = _StaticScorer(cost)
    scorer.zero_cost = 1.3
    monkeypatch.setattr(offline, "EpisodeScorer", lambda plan, machine, episode, motion=None: scorer)
    monkeypatch.setattr(offline, "stability_record", lambda plan, machine, ep, g, motion=None: {"flagged": abs(g[0]) > 0.1})
    plan = replace(load_plan(config_dir() / "tuning_crane.yaml"), max_iterations=40, min_iterations=40, stop_grid={})
    r = offline.tune_point(plan, next(e for e in plan.episodes if e.at_rest))
    assert "backed off to 0.5 x" in r.note
    assert abs(r.gains[0]) <= 0.1 and 1.0 < r.cost < 1.2


def test_extremum_seeking_from_zero_gains_reaches_fig_30s_optimum_when_the_bounds_bracket_it():
    """Seed Fig. 29-30 at a reduced size: M_L 1000 kg, the outer boom's full-lever raise step from
    psi_min (57 deg), the crane plan's cost and seeker from zero gains, D* bounds three times the
    plan's (over the plan's the best lies on the D* bound, 0.004, where the seeker, which keeps its
    estimate a dither inside, cannot go: bench/es_convergence.py). A dense grid's best over those
    bounds is J/J_ol 0.258, over the plan's bounds 0.329: below 0.30 is beyond any gains the plan's
    bounds allow; the open loop and zero gains score 1.0."""
    from hydrodamp_common.operator_profile import load_profiles
    from hydrodamp_tuner.episode import Episode, with_start
    from hydrodamp_tuner.offline import tune_point
    plan = load_plan(config_dir() / "tuning_crane.yaml")
    gains = [b.linear() for b in plan.gains]
    gains = [replace(b, lower=3 * b.lower, upper=3 * b.upper) if b.name == "D" else b for b in gains]
    plan = replace(plan, gains=gains, max_iterations=40, min_iterations=40)
    raise_ep = next(e for e in plan.episodes if e.direction == "raise" and e.current == 1.0)
    angle = float(np.degrees(load_profiles(config_dir() / "cycles.yaml")["seed_7_3_raise_step"].initial_angles[plan.section]))
    ep = Episode("fig30_1000kg", plan.section, "raise", 1000.0, angle,
                 with_start(raise_ep.profile, plan.section, angle, 1000.0), raise_ep.cost)
    r = tune_point(plan, ep)
    assert not r.error
    assert r.cost / r.open_loop_cost < 0.30, (r.gains, r.cost / r.open_loop_cost)
    assert r.gains[1] > 0.004                     # beyond the plan's bound, where the optimum is
