"""How much the shipped crane gain schedule damps at every point it was tuned for.

Runs every episode of the tuning plan (``config/tuning_crane.yaml``) in-process with the schedule
as the controller uses it (table lookup at the point's load and at the boom's angle while it moves)
and against open loop, scored by the plan's cost (tip accelerometer, seed Eq. 9.3, plus the travel
lost beyond 5 %).

    python bench/schedule_quality.py [--plan tuning_crane] [--schedule gain_schedule_crane]
                                     [--grid 6 4] [--target 50] [--jobs 2]

One ``name: value`` line per point (``<point>_reduction_pct``). With ``--grid NP ND``, every point
below ``--target`` also runs a grid of P*, D* on its own episode (``<point>_grid_best_reduction_pct``):
zero and, towards each of the plan's bounds, the bound halved NP (ND) - 1 times, so small gains (the
part-lever points want ~0.01) are as well covered as large ones: whether the seeker missed
something, or the point has nothing more to give at this cost. Then the final angle difference of the worst point, last
``worst_point_reduction_pct``.
"""
from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_tuner.offline import EpisodeScorer, evaluate_schedule, halving_grid
from hydrodamp_tuner.plan import load_plan


def grid_best(plan_name: str, episode_name: str, n_p: int, n_d: int) -> tuple[float, float, float]:
    """(best reduction %, P*, D*) of the grid on one point's episode."""
    plan = load_plan(plan_name)
    ep = next(e for e in plan.episodes if e.name == episode_name)
    score = EpisodeScorer(plan, load_machine(resolve_config(plan.machine)), ep)
    best = (0.0, 0.0, 0.0)
    for g in halving_grid(plan.gains, {"P": n_p, "D": n_d}):
        red = 100.0 * (1.0 - score(g) / score.open_loop_cost)
        if red > best[0]:
            best = (red, float(g[0]), float(g[1]))
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plan", default="tuning_crane")
    ap.add_argument("--schedule", default="gain_schedule_crane")
    ap.add_argument("--grid", type=int, nargs=2, metavar=("NP", "ND"), default=None)
    ap.add_argument("--target", type=float, default=50.0, help="reduction %% every point should reach")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    plan = load_plan(args.plan)
    if args.grid and not {"P", "D"} <= {b.name for b in plan.gains}:
        ap.error("--grid: the plan must tune P and D")
    machine = load_machine(resolve_config(plan.machine))
    sched = load_schedule(resolve_config(args.schedule), machine.section_names)
    results = evaluate_schedule(plan, sched)
    for r in results:
        print(f"{r.episode.name}_reduction_pct: {r.reduction_pct:.1f}")
    if args.grid:
        short = [r.episode.name for r in results if r.reduction_pct < args.target]
        with ProcessPoolExecutor(args.jobs) as ex:
            bests = list(ex.map(grid_best, [args.plan] * len(short), short, [args.grid[0]] * len(short),
                                [args.grid[1]] * len(short)))
        for name, (red, p, d) in zip(short, bests):
            print(f"{name}_grid_best_reduction_pct: {red:.1f}")
            print(f"{name}_grid_best_p_d: {p:+.4f},{d:+.5f}")
        if bests:
            print(f"grid_best_below_target_points: {sum(b[0] < args.target for b in bests)} of {len(short)}")
    worst = min(results, key=lambda r: r.reduction_pct)
    print(f"worst_point: {worst.episode.name}")
    print(f"worst_point_final_angle_diff_deg: {worst.final_angle_diff_deg:+.2f}")
    print(f"worst_point_reduction_pct: {worst.reduction_pct:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
