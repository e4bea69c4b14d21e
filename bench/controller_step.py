"""One damping-controller step in-process: the shipped crane schedule, pressure feedback, 2 sections.

The controller is built as the node builds it (``DampingController.for_machine``: the valve's
metering maps and the sensor plausibility checks from the description) and gets every input the
damping path needs - both workport pressures with sensor noise, the load estimate and the
estimator's joint angles (the schedule is over load and angle) - with the outer boom's lever held
in the metering range, so each step looks the gains up, runs both compensators and shapes the
command. The bench checks that it timed that path: the outer boom's supervisor must be damping at
every timed step (a fallback step skips the lookup and the compensators and would time something
else). Same-run baseline: the two compensators alone.

Prints ``step_us_p99``, ``compensators_only_us_median``, ``ratio_vs_compensators`` and last
``step_us_median``.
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
from hydrodamp_controller.supervisor import Mode, SupervisorConfig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20000, help="timed steps")
    args = ap.parse_args()
    machine = load_machine(config_dir() / "crane.yaml")
    names = machine.section_names
    sched = load_schedule(config_dir() / "gain_schedule_crane.yaml", names)
    ctl = DampingController.for_machine(machine, 0.002, sched, SupervisorConfig(recovery_hold_s=0.0, recovery_ramp_s=0.0))
    comps = [H10Compensator(0.002, 1.0) for _ in names]
    for c in comps:
        c.set_gains(np.array([-0.05, 0.0, -0.001]), immediately=True)
    rng = np.random.default_rng(0)
    cmd = np.array([0.0, 0.7])
    ages = np.zeros(len(names))
    angles = np.radians([45.0, 115.0])
    times, base, modes = [], [], []
    for i in range(args.steps + 1000):
        ring = 20e5 * math.sin(i * 0.04)
        pr = np.array([100e5, 100e5 + ring]) + rng.normal(0, 0.3e5, len(names))
        pl = np.array([20e5, 20e5 - 0.3 * ring]) + rng.normal(0, 0.3e5, len(names))
        t0 = time.perf_counter()
        ctl.step(cmd, pr, pl, ages, 500.0, 0.0, estimate_age=0.0, angles=angles)
        t1 = time.perf_counter()
        for c, p in zip(comps, pr):
            c.step(p * 1e-6)
        t2 = time.perf_counter()
        if i >= 1000:
            times.append(t1 - t0)
            base.append(t2 - t1)
            modes.append(ctl.status[1].mode)
    damping = sum(m is Mode.DAMPING for m in modes)
    if damping != len(modes):
        raise SystemExit(f"the outer boom damped in {damping} of {len(modes)} timed steps "
                         f"({ctl.status[1].reason}): this would not time the damping path")
    step = float(np.median(times)) * 1e6
    comp = float(np.median(base)) * 1e6
    print(f"step_us_p99: {np.percentile(times, 99) * 1e6:.1f}")
    print(f"compensators_only_us_median: {comp:.1f}")
    print(f"ratio_vs_compensators: {step / comp:.2f}")
    print(f"step_us_median: {step:.1f}")


if __name__ == "__main__":
    main()
