#!/usr/bin/env python3
"""One H9 estimator step in-process: median and p99 over the seed 7.1 cycle.

Inputs are recorded first from the simulator (sensor noise on), so only the estimator is timed.
Baseline measured in the same run: the workport-flow block alone (block 1 of seed Fig. 45), the part
every estimator needs. Prints `name: value` lines, headline last.
"""
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
for pkg in ("hydrodamp_plant", "hydrodamp_estimator"):
    sys.path.insert(0, str(REPO / "src" / pkg))

from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_estimator.h9 import H9Estimator
from hydrodamp_estimator.valve_flow import WorkportFlowModel
from hydrodamp_plant.simulator import Simulator


def main() -> None:
    m = load_machine(REPO / "config" / "crane.yaml")
    cycle = load_profiles(REPO / "config" / "cycles.yaml")["seed_7_1"]
    sim = Simulator(m.with_load(500.0), noise=True)
    samples, strokes = [], []
    for i in range(int(cycle.duration / 0.002)):
        cmd = cycle.command(i * 0.002, m.section_names)
        sim.step(cmd, 0.002)
        rd = sim.read_sensors()
        samples.append((rd.p_wr.copy(), rd.p_wl.copy(), cmd))
        strokes.append([x.stroke for x in sim.truth().sections])
    for sensors in ("workport",):
        h9 = H9Estimator(m, 0.002, sensors)
        flows = WorkportFlowModel(m, 0.002, sensors)
        for s in samples[:200]:      # warm-up: numba's cached code loads on first use
            h9.step(*s)
            flows.step(s[2], s[0], s[1])
        t_h9, t_fl = [], []
        for s in samples:
            t0 = time.perf_counter()
            h9.step(*s)
            t1 = time.perf_counter()
            flows.step(s[2], s[0], s[1])
            t2 = time.perf_counter()
            t_h9.append(t1 - t0)
            t_fl.append(t2 - t1)
        t_h9, t_fl = np.array(t_h9) * 1e6, np.array(t_fl) * 1e6
        # what was timed is a working estimator: its stroke follows the simulator's at the end
        est = h9.step(*samples[-1])
        err = np.abs(np.asarray(est.stroke) - np.asarray(strokes[-1])).max()
        if not err < 0.02:
            raise SystemExit(f"the estimate is {err * 1e3:.0f} mm off the simulated stroke: this would not time H9")
        print(f"steps: {len(t_h9)}")
        print(f"flow_block_step_us_median: {np.median(t_fl):.1f}")
        print(f"step_us_p99: {np.percentile(t_h9, 99):.1f}")
        print(f"step_ratio_vs_flow_block: {np.median(t_h9) / np.median(t_fl):.1f}")
        print(f"step_us_median: {np.median(t_h9):.1f}")


if __name__ == "__main__":
    main()
