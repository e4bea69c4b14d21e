#!/usr/bin/env python3
"""Speed of one in-process episode of the seed 7.1 cycle on one core.

Baseline measured in the same run: the same episode stepping only (no truth/sensor reads), so the
cost of observing the machine every 2 ms is visible. Prints `name: value` lines, headline last.
"""
import argparse
import resource
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src" / "hydrodamp_plant"))

from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_plant.cycle_metrics import run_profile
from hydrodamp_plant.simulator import Simulator


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    m = load_machine(REPO / "config" / "crane.yaml")
    cycle = load_profiles(REPO / "config" / "cycles.yaml")["seed_7_1"]
    t0 = time.perf_counter()
    run_profile(m, cycle, noise=True)          # includes numba's load of the cached compiled code
    first = time.perf_counter() - t0
    check = Simulator(m, noise=False, initial_angles=cycle.initial_angles)
    a0, moved = check.angles().copy(), 0.0
    for i in range(int(cycle.duration / 0.002)):
        check.step(cycle.command(i * 0.002, m.section_names), 0.002)
        moved = max(moved, float(abs(check.angles() - a0).max()))
    # what is timed must be the cycle: the boom really moves through it
    if moved < 0.05:
        raise SystemExit("the cycle did not move the simulated boom: this would not time an episode")
    best_full = best_step = float("inf")
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        run_profile(m, cycle, noise=True)
        best_full = min(best_full, time.perf_counter() - t0)
        sim = Simulator(m, noise=False, initial_angles=cycle.initial_angles)
        names = m.section_names
        t0 = time.perf_counter()
        for i in range(int(cycle.duration / 0.002)):
            sim.step(cycle.command(i * 0.002, names), 0.002)
        best_step = min(best_step, time.perf_counter() - t0)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"cycle_duration_s: {cycle.duration:.1f}")
    print(f"integration_step_us: {m.integration.step * 1e6:.0f}")
    print(f"first_run_s: {first:.2f}")
    print(f"episode_wall_s: {best_full:.3f}")
    print(f"stepping_only_realtime_factor: {cycle.duration / best_step:.1f}")
    print(f"peak_memory_mb: {peak_mb:.0f}")
    print(f"realtime_factor: {cycle.duration / best_full:.1f}")


if __name__ == "__main__":
    main()
