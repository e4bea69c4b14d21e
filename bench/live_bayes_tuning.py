#!/usr/bin/env python3
"""Live fine-tuning in tens of episodes on a machine of another structure than the description.

The machine is the second plant's node (hydrodamp_second_plant.boom_node) in real time; the
estimator and the controller (commissioning mode) run on its first-guess description
(config/open_centre_boom_first_guess.yaml, 20-50 % off the data sheet), from the offline schedule
the tuner wrote for the point on that description. ``tuner live --method gp`` then fine-tunes the
point (``--point``) over ROS: a Gaussian-process model of J / J_ol over the gains, the first
guess's in-process J as its prior mean, the start's repeats as its noise, each episode inside a
trust region and a safe set, the result confirmed by ``--confirm`` interleaved re-runs of start and
result before it is written; at most ``--episodes`` episodes in all (open loop, search,
confirmations). Baselines in the same run, in-process on the second plant itself: the start's
gains, and the best of a ``--grid`` x ``--grid`` grid over the plan's gain bounds (what a search
with the real machine in-process could find). Every set of gains is scored in-process on the
second plant (J / J_ol, the plan's cost).

Prints ``episodes``, ``j_start``, ``j_live``, ``j_grid_best``, ``written_not_worse`` (1: the
written gains cost no more than the start's) and last ``live_share_of_grid_best``:
(J_start - J_live) / (J_start - J_grid_best) (goal >= 0.5).

    python bench/live_bayes_tuning.py [--point stop_after_lower_35_400kg] [--episodes 30] [--confirm 2] [--grid 9]
"""
from __future__ import annotations

import argparse
import itertools
import os
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "95")

import numpy as np

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_controller.gain_schedule import DIRECTIONS, load_schedule
from hydrodamp_second_plant.open_centre_boom import loop_plant
from hydrodamp_tuner.live import start_gains
from hydrodamp_tuner.offline import EpisodeScorer, tune_point
from hydrodamp_tuner.plan import load_plan, select_episodes
from hydrodamp_tuner.results import schedule_from_results, write_schedule
from node_procs import live_result, node, stop

FIRST_GUESS = "open_centre_boom_first_guess"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--point", default="stop_after_lower_35_400kg", help="the open-centre plan's point")
    ap.add_argument("--episodes", type=int, default=30, help="live episodes in all (open loop, search, confirmations)")
    ap.add_argument("--confirm", type=int, default=2, help="re-runs of the start and of the result, each")
    ap.add_argument("--grid", type=int, default=9, help="grid points per gain of the in-process baseline")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="hydrodamp_live_gp_"))
    desc = resolve_config(FIRST_GUESS)
    plan = replace(load_plan(config_dir() / "tuning_open_centre_boom.yaml"), machine=str(desc))
    (ep,) = select_episodes(plan, f"^{args.point}$")
    machine = load_machine(desc)

    print(f"offline: {args.point} on {desc.name}", file=sys.stderr, flush=True)
    r_fg = tune_point(plan, ep)
    sched_path = tmp / "schedule_first_guess.yaml"
    write_schedule(sched_path, schedule_from_results(plan, machine.section_names, machine.name, [r_fg]),
                   "# offline, on the first guess\n")
    sched = load_schedule(sched_path, machine.section_names, allow_flagged=True)
    motion = {d: t for d, t in sched.tables[plan.section].items() if d in DIRECTIONS} if ep.at_rest else None
    truth = EpisodeScorer(plan, machine, ep, motion, plant=loop_plant())

    def J(g) -> float:
        return truth(np.asarray(g, float)) / truth.open_loop_cost

    g0 = start_gains(plan, sched, ep)
    j_start = J(g0)
    print(f"grid: {args.grid} x {args.grid} on the second plant in-process", file=sys.stderr, flush=True)
    axes = [np.linspace(b.lower, b.upper, args.grid) for b in plan.gains]
    j_grid = min(J(g) for g in itertools.product(*axes))

    iterations = args.episodes - 1 - 2 * args.confirm
    boom = node("hydrodamp_second_plant.boom_node", f"load_kg:={ep.load}", f"initial_deg:={ep.angle_deg}")
    est = node("hydrodamp_estimator.estimator_node", f"machine:={desc}")
    ctl = node("hydrodamp_controller.controller_node", f"machine:={desc}", f"schedule:={sched_path}",
               "commissioning:=true", "allow_flagged_gains:=true", "recovery_hold_s:=0.1", "recovery_ramp_s:=0.1",
               "input_timeout_s:=0.2")
    out = tmp / "live"
    try:
        r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(config_dir() / "tuning_open_centre_boom.yaml"),
                            "--points", f"^{args.point}$", "--out", str(out), "--from", str(sched_path), "--hold-enable",
                            "--method", "gp", "--prior-machine", str(desc),
                            "--iterations", str(iterations), "--confirm", str(args.confirm),
                            "--angle-topic", "/hydrodamp/joint_states"],
                           capture_output=True, text=True, timeout=3600)
    finally:
        stop(boom, est, ctl)
    print(r.stderr[-6000:], file=sys.stderr)
    if r.returncode != 0:
        raise SystemExit(f"tuner live failed ({r.returncode})")
    episodes, g_live = live_result(r.stderr, out, args.point, machine.section_names, plan)
    j_live = J(g_live)
    print(f"episodes: {episodes}")
    print(f"j_start: {j_start:.4f}")
    print(f"j_live: {j_live:.4f}")
    print(f"j_grid_best: {j_grid:.4f}")
    print(f"written_not_worse: {int(j_live <= j_start + 1e-9)}")
    room = j_start - j_grid
    # a start the grid cannot beat leaves nothing to find: keeping it is the whole of the share
    share = (j_start - j_live) / room if room > 1e-6 else float(j_live <= j_start + 1e-9)
    print(f"live_share_of_grid_best: {share:.2f}")


if __name__ == "__main__":
    main()
