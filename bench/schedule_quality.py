"""How much the shipped crane gain schedule damps at every point it was tuned for.

Runs every episode of the tuning plan (``config/tuning_crane.yaml``) in-process with the schedule
as the controller uses it (table lookup at the point's load and at the boom's angle while it moves)
and against open loop, scored by the plan's cost (tip accelerometer, seed Eq. 9.3).

    python bench/schedule_quality.py [--plan tuning_crane] [--schedule gain_schedule_crane]

One ``name: value`` line per point (``<point>_reduction_pct``), then the final angle difference of
the worst point, last ``worst_point_reduction_pct``.
"""
from __future__ import annotations

import argparse

from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_plant.machine import load_machine, resolve_config
from hydrodamp_tuner.offline import evaluate_schedule
from hydrodamp_tuner.plan import load_plan


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plan", default="tuning_crane")
    ap.add_argument("--schedule", default="gain_schedule_crane")
    args = ap.parse_args(argv)
    plan = load_plan(args.plan)
    machine = load_machine(resolve_config(plan.machine))
    sched = load_schedule(resolve_config(args.schedule), machine.section_names)
    results = evaluate_schedule(plan, sched)
    for r in results:
        print(f"{r.episode.name}_reduction_pct: {r.reduction_pct:.1f}")
    worst = min(results, key=lambda r: r.reduction_pct)
    print(f"worst_point: {worst.episode.name}")
    print(f"worst_point_final_angle_diff_deg: {worst.final_angle_diff_deg:+.2f}")
    print(f"worst_point_reduction_pct: {worst.reduction_pct:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
