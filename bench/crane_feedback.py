"""Pressure feedback against acceleration feedback on the crane (seed 6.4, 7.5, 1.3.1), both tuned.

Two points: seed Fig. 30's (M_L = 1000 kg, outer-boom lever step 0 -> 100 % from psi_min = 57 deg)
and one lowering point (500 kg, lever 0 -> -100 % from psi = 130 deg). At each, the extremum seeker
tunes P*, D* from zero gains with the shipped plan's cost (tip vibration, Eq. 9.3, + lost travel
beyond 5 %), once with pressure feedback (p_WR - p_WL, MPa) and once with the tip accelerometer
(across-boom reading, m/s^2; gain bounds scaled to that signal), so a user can see whether the
accelerometer is worth its wiring on this machine.

    python bench/crane_feedback.py [--jobs 2]

Prints ``<point>_<feedback>_j_over_open_loop`` lines and the final angle change, last
``accel_vs_pressure_fig30_ratio`` (J with acceleration feedback / J with pressure feedback at the
Fig. 30 point; below 1: the accelerometer damps better).
"""
from __future__ import annotations

import argparse
import math
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

from hydrodamp_tuner.episode import Episode, scale_lever, with_start
from hydrodamp_tuner.extremum_seeking import GainBounds
from hydrodamp_tuner.offline import tune_point
from hydrodamp_tuner.plan import load_plan

# the accelerometer reads +-10 m/s^2 where the pressure difference swings +-10 MPa: like bounds
ACCEL_GAINS = [GainBounds("P", -0.05, 0.05), GainBounds("D", -0.002, 0.002)]


def points(plan) -> list[Episode]:
    raise_ep = next(e for e in plan.episodes if e.direction == "raise" and e.current == 1.0)
    lower_ep = next(e for e in plan.episodes if e.direction == "lower" and e.current == 1.0)
    fig30 = Episode("fig30_raise_1000kg", plan.section, "raise", 1000.0, 57.0,
                    with_start(scale_lever(raise_ep.profile, plan.section, 1.0), plan.section, 57.0, 1000.0), raise_ep.cost)
    lower = Episode("lower_130_500kg", plan.section, "lower", 500.0, 130.0,
                    with_start(lower_ep.profile, plan.section, 130.0, 500.0), lower_ep.cost)
    return [fig30, lower]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plan", default="tuning_crane")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    base = load_plan(args.plan)
    plans = {"pressure": base, "acceleration": replace(base, feedback="acceleration", gains=ACCEL_GAINS)}
    eps = points(base)
    with ProcessPoolExecutor(args.jobs) as ex:
        futures = {(fb, ep.name): ex.submit(tune_point, plan, ep) for fb, plan in plans.items() for ep in eps}
        results = {k: f.result() for k, f in futures.items()}
    print("| point | feedback | P* | D* | J / J open loop | iterations |")
    print("|---|---|---|---|---|---|")
    for (fb, name), r in results.items():
        print(f"| {name} | {fb} | {r.gain('P'):.4g} | {r.gain('D'):.4g} | {r.cost / r.open_loop_cost:.3f} | {r.iterations} |")
    for (fb, name), r in results.items():
        print(f"{name}_{fb}_j_over_open_loop: {r.cost / r.open_loop_cost:.4f}")
    p = results[("pressure", eps[0].name)]
    a = results[("acceleration", eps[0].name)]
    ratio = a.cost / p.cost if p.cost > 0 else math.nan
    print(f"accel_vs_pressure_fig30_ratio: {ratio:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
