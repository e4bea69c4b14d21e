"""Extremum seeking against a dense grid and Nelder-Mead on seed Fig. 30's case.

Scheduling point: M_L = 1000 kg, outer-boom lever step 0 -> 100 % held 1.5 s from psi_min = 57 deg
(seed 7.3's start), pressure feedback, and the shipped tuning plan's gains, cost (tip
accelerometer, Eq. 9.3, plus lost travel beyond 5 %), authority and latency. The grid runs every (P*, D*) of a dense grid on
the same episode; the extremum seeker starts from zero gains as the seed does. Then both methods
again with measurement noise on the cost (``--noise``, a fraction of the open-loop cost, as a real
machine's episodes never repeat exactly): scipy's Nelder-Mead (bounded, same budget of episodes) and
the extremum seeker; each one's end point is scored without noise.

At this point the plan's bounds cut the optimum off: the best D* of a grid over them lies on the
bound (0.004), and a grid three times as wide in D* finds a cost about a fifth lower at 0.006. A
grid whose best lies on its edge is no fair reference, and the seeker keeps its estimate a dither
inside the bounds, so it can never reach an optimum on them. The grid and the searches therefore
run over the plan's bounds times ``--widen`` (the grid's best is printed with whether it lies on an
edge); the plan's own bounds are run too, the grid as the points of the wide grid within them, the
seeker as the tuner runs it and with a slower dither decay (the measured reason it stops short there).

    python bench/es_convergence.py [--grid 41 31] [--widen 1 3] [--jobs 2] [--noise 0.03]

Prints ``name: value`` lines; the last is ``iterations_to_5pct``: the first iteration whose episode
cost was within 5 % of the wide grid's best.
"""
from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np
from scipy.optimize import minimize

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_tuner.episode import Episode, with_start
from hydrodamp_tuner.extremum_seeking import ExtremumSeeker
from hydrodamp_tuner.offline import EpisodeScorer, tune_point
from hydrodamp_tuner.plan import load_plan

LOAD = 1000.0


def fig30_episode(plan) -> Episode:
    # the full-lever episode: the plan's first raise episode is its 80 % point since the schedule
    # got a current axis, and this benchmark ran that one until it was noticed
    raise_ep = next(e for e in plan.episodes if e.direction == "raise" and e.current == 1.0)
    angle = float(np.degrees(load_profiles(config_dir() / "cycles.yaml")["seed_7_3_raise_step"].initial_angles[plan.section]))
    return Episode("fig30_1000kg", plan.section, "raise", LOAD, angle, with_start(raise_ep.profile, plan.section, angle, LOAD),
                   raise_ep.cost)


def _scorer(plan, ep):
    return EpisodeScorer(plan, load_machine(resolve_config(plan.machine)), ep)


def grid_row(plan, ep, p: float, ds: list[float]) -> list[float]:
    score = _scorer(plan, ep)
    return [score(np.array([p, d])) / score.open_loop_cost for d in ds]


def es_noisy(plan, ep, noise: float, seed: int, budget: int) -> tuple[np.ndarray, float]:
    score = _scorer(plan, ep)
    rng = np.random.default_rng(seed)
    es = ExtremumSeeker(plan.gains, plan.es)
    for _ in range(budget - 1):
        es.update(score(es.gains()) / score.open_loop_cost + noise * rng.standard_normal())
    g = es.estimate()
    return g, score(g) / score.open_loop_cost


def nelder_mead_noisy(plan, ep, noise: float, seed: int, budget: int) -> tuple[np.ndarray, float]:
    score = _scorer(plan, ep)
    rng = np.random.default_rng(seed)
    b = plan.gains

    def f(u):
        g = np.array([bi.denormalise(ui) for bi, ui in zip(b, u)])
        return score(g) / score.open_loop_cost + noise * rng.standard_normal()

    u0 = np.array([bi.normalise(bi.start) for bi in b])
    res = minimize(f, u0, method="Nelder-Mead", bounds=[(-1.0, 1.0)] * len(b),
                   options={"maxfev": budget - 1, "initial_simplex": np.vstack([u0, u0 + 0.35 * np.eye(len(b))])})
    g = np.array([bi.denormalise(ui) for bi, ui in zip(b, res.x)])
    return g, score(g) / score.open_loop_cost


def edge(values: np.ndarray, i: int) -> str:
    return "lower bound" if i == 0 else "upper bound" if i == len(values) - 1 else "interior"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plan", default="tuning_crane")
    ap.add_argument("--grid", type=int, nargs=2, default=[41, 31], metavar=("NP", "ND"))
    ap.add_argument("--widen", type=float, nargs=2, default=[1.0, 3.0], metavar=("P", "D"),
                    help="the grid's and the searches' bounds: the plan's times these")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--noise", type=float, default=0.03)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    plan = load_plan(args.plan)
    # the seed's single, linear search (the plan's second, fine search is for part-lever points)
    plan = replace(plan, max_iterations=150, gains=[b.linear() for b in plan.gains])
    wide = replace(plan, gains=[replace(b, lower=b.lower * w, upper=b.upper * w) for b, w in zip(plan.gains, args.widen)])
    slow = replace(plan, es=replace(plan.es, alpha_decay=0.99, alpha_min=0.01), max_iterations=300, min_iterations=300)
    ep = fig30_episode(plan)
    ps = np.linspace(wide.gains[0].lower, wide.gains[0].upper, args.grid[0])
    ds = np.linspace(wide.gains[1].lower, wide.gains[1].upper, args.grid[1])
    t0 = time.monotonic()
    with ProcessPoolExecutor(args.jobs) as ex:
        es_f = ex.submit(tune_point, wide, ep)
        es_plan_f = ex.submit(tune_point, plan, ep)
        es_slow_f = ex.submit(tune_point, slow, ep)
        rows = [ex.submit(grid_row, plan, ep, p, list(ds)) for p in ps]
        es_n = ex.submit(es_noisy, wide, ep, args.noise, args.seed, plan.max_iterations)
        nm_n = ex.submit(nelder_mead_noisy, wide, ep, args.noise, args.seed, plan.max_iterations)
        grid = np.array([r.result() for r in rows])
        print(f"grid done in {time.monotonic() - t0:.0f} s", file=sys.stderr, flush=True)
        es, es_plan, es_slow = es_f.result(), es_plan_f.result(), es_slow_f.result()
        g_esn, j_esn = es_n.result()
        g_nm, j_nm = nm_n.result()
    i, j = np.unravel_index(np.argmin(grid), grid.shape)
    j_grid = float(grid[i, j])
    # the plan's bounds: the wide grid's points within them (a grid of the plan's own)
    b = plan.gains
    ip = np.flatnonzero((ps >= b[0].lower - 1e-12) & (ps <= b[0].upper + 1e-12))
    jd = np.flatnonzero((ds >= b[1].lower - 1e-12) & (ds <= b[1].upper + 1e-12))
    sub = grid[np.ix_(ip, jd)]
    pi, pj = np.unravel_index(np.argmin(sub), sub.shape)
    j_plan_grid = float(sub[pi, pj])
    es_ratio = es.cost / es.open_loop_cost
    k5 = next((it.k for it in es.history if it.cost <= 1.05 * j_grid), None)
    print(f"grid_episodes: {grid.size}")
    print(f"open_loop_cost: {es.open_loop_cost:.4g}")
    print(f"grid_P_range: {ps[0]:.4g} .. {ps[-1]:.4g}")
    print(f"grid_D_range: {ds[0]:.4g} .. {ds[-1]:.4g}")
    print(f"grid_best_P: {ps[i]:.4g} ({edge(ps, i)})")
    print(f"grid_best_D: {ds[j]:.4g} ({edge(ds, j)})")
    print(f"grid_best_j_over_open_loop: {j_grid:.4f}")
    print(f"plan_bounds_grid_best_P: {ps[ip][pi]:.4g} ({edge(ip, pi)})")
    print(f"plan_bounds_grid_best_D: {ds[jd][pj]:.4g} ({edge(jd, pj)})")
    print(f"plan_bounds_grid_best_j_over_open_loop: {j_plan_grid:.4f}")
    print(f"plan_bounds_es_j_over_plan_bounds_grid: {es_plan.cost / es_plan.open_loop_cost / j_plan_grid:.4f}")
    print(f"plan_bounds_es_iterations_run: {es_plan.iterations}")
    print(f"plan_bounds_es_slow_decay_j_over_plan_bounds_grid: {es_slow.cost / es_slow.open_loop_cost / j_plan_grid:.4f}")
    print(f"es_P: {es.gains[0]:.4g}")
    print(f"es_D: {es.gains[1]:.4g}")
    print(f"es_j_over_open_loop: {es_ratio:.4f}")
    print(f"es_iterations_run: {es.iterations}")
    print(f"es_converged: {es.converged}")
    print(f"j_es_over_j_grid: {es_ratio / j_grid:.4f}")
    print(f"noise_fraction_of_open_loop: {args.noise:g}")
    print(f"es_noisy_j_over_j_grid: {j_esn / j_grid:.4f}")
    print(f"nelder_mead_noisy_j_over_j_grid: {j_nm / j_grid:.4f}")
    print(f"nelder_mead_noisy_P: {g_nm[0]:.4g}")
    print(f"nelder_mead_noisy_D: {g_nm[1]:.4g}")
    print(f"wall_s: {time.monotonic() - t0:.0f}")
    print(f"iterations_to_5pct: {k5 if k5 is not None else 'not reached'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
