"""One damping-controller step in-process (the shipped crane schedule, pressure feedback, 2 sections).

Prints the median of the full step (supervision, schedule lookup, H10 per section) and, as the
same-run baseline, the median of the compensators alone; last line ``step_us_median: N``.
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_controller.compensator import H10Compensator
from hydrodamp_controller.controller import DampingController
from hydrodamp_controller.gain_schedule import load_schedule


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=20000)
    args = ap.parse_args()
    machine = load_machine(config_dir() / "crane.yaml")
    names = machine.section_names
    sched = load_schedule(config_dir() / "gain_schedule_crane.yaml", names)
    ctl = DampingController(names, 0.002, sched)
    comps = [H10Compensator(0.002, 1.0) for _ in names]
    rng = np.random.default_rng(0)
    cmd = np.array([0.0, 0.7])
    ages = np.zeros(len(names))
    pl = np.full(len(names), 20e5)
    times, base = [], []
    for i in range(args.steps):
        pr = np.full(len(names), 100e5 + 20e5 * math.sin(i * 0.04)) + rng.normal(0, 0.3e5, len(names))
        t0 = time.perf_counter()
        ctl.step(cmd, pr, pl, ages, 500.0, 0.0)
        t1 = time.perf_counter()
        for c, p in zip(comps, pr):
            c.step(p * 1e-6)
        t2 = time.perf_counter()
        if i > 1000:
            times.append(t1 - t0)
            base.append(t2 - t1)
    step = float(np.median(times)) * 1e6
    comp = float(np.median(base)) * 1e6
    print(f"step_us_p99: {np.percentile(times, 99) * 1e6:.1f}")
    print(f"compensators_only_us_median: {comp:.1f}")
    print(f"ratio_vs_compensators: {step / comp:.2f}")
    print(f"step_us_median: {step:.1f}")


if __name__ == "__main__":
    main()
