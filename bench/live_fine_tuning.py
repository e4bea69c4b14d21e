#!/usr/bin/env python3
"""Live fine-tuning on the plant node from the offline schedule of a wrong description.

The "real" machine is the plant node running config/excavator.yaml; the offline schedule was tuned
in-process on a description off by 25 % in eight parameters (bench/calibration.py's perturbation),
as a commissioning engineer's first, uncalibrated description would be. One stop point
(``--point``) is then fine-tuned live: plant, estimator and controller (commissioning mode, the
offline schedule) as separate processes in lockstep on the plant's /clock (``--real-time``: on the
wall clock), ``tuner live --from`` that schedule with a small
dither, the enable held by the tuner (``--hold-enable``), ``--confirm`` re-runs, at most
``--episodes`` episodes in all. Baselines in the same run, in-process on the true description: the
offline schedule's gains at the point, and the in-process optimum (the point tuned offline on the
true description). Each set of gains is scored in-process on the true description (J / J_ol).

Prints ``episodes``, ``j_offline_wrong``, ``j_live``, ``j_optimum``, ``offline_gap_pct`` and last
``live_gap_pct``: 100 (J_live - J_opt) / J_opt.

    python bench/live_fine_tuning.py [--point stop_after_lower_45_500kg] [--episodes 30] [--confirm 5] [--real-time]
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "94")

import numpy as np
import yaml
from calibration import PERTURBATION  # bench/ is the script's directory

from hydrodamp_common.config_files import config_dir, read_yaml_extends
from hydrodamp_tuner import calibration as C
from hydrodamp_tuner.offline import EpisodeScorer, run_episode, tune_point
from hydrodamp_tuner.plan import load_plan, select_episodes
from hydrodamp_tuner.results import schedule_from_results, write_schedule
from node_procs import live_result, node, stop


def score(plan, machine, ep, gains) -> float:
    """J / J_ol of ``gains`` (plan order) on the episode, in-process."""
    s = EpisodeScorer(plan, machine, ep)
    return s.score(run_episode(plan, machine, ep, np.asarray(gains, float))) / s.open_loop_cost


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--point", default="stop_after_lower_45_500kg", help="the excavator plan's point")
    ap.add_argument("--episodes", type=int, default=30, help="live episodes in all (open loop, search, confirmations)")
    ap.add_argument("--confirm", type=int, default=5,
                    help="re-runs of the start and of the result, each (three leave Welch's test little power)")
    ap.add_argument("--dither", type=float, default=None, help="tuner live --dither (default: the tuner's)")
    ap.add_argument("--real-time", action="store_true", help="the graph on the wall clock, not in lockstep on /clock")
    args = ap.parse_args()
    from hydrodamp_common.description import load_machine
    tmp = Path(tempfile.mkdtemp(prefix="hydrodamp_live_"))
    base = config_dir() / "excavator.yaml"
    wrong = read_yaml_extends(base)
    for path, f in PERTURBATION.items():
        C.set_value(wrong, path, C.get_value(wrong, path) * f)
    wrong_path = tmp / "excavator_wrong.yaml"
    wrong_path.write_text(yaml.safe_dump(wrong, sort_keys=False))
    plan = load_plan(config_dir() / "tuning_excavator.yaml")
    if not args.real_time:
        # in-process as the lockstep graph runs: its command for a sample acts on the next step,
        # without the plan's sample of node-graph latency (measured on this point: the same gains
        # live in lockstep and in-process at 0 samples J/J_ol 0.13-0.2 and 0.139 at the wrong
        # description's gains, 0.126 and 0.130 at the optimum; at the plan's 1 sample the wrong
        # gains sink the boom 0.7 deg after the stop, J/J_ol 2.16)
        plan = replace(plan, delay_samples=0)
    (ep,) = select_episodes(plan, f"^{args.point}$")
    true_machine = load_machine(base)

    # the offline schedule of the wrong description (the point alone), and the true optimum
    wrong_plan = replace(plan, machine=str(wrong_path))
    r_wrong = tune_point(wrong_plan, select_episodes(wrong_plan, f"^{args.point}$")[0])
    sched = schedule_from_results(wrong_plan, true_machine.section_names, true_machine.name, [r_wrong])
    sched_path = tmp / "schedule_wrong.yaml"
    write_schedule(sched_path, sched, "# offline, on the wrong description\n")
    r_opt = tune_point(plan, ep)
    j_wrong = score(plan, true_machine, ep, r_wrong.gains)
    j_opt = score(plan, true_machine, ep, r_opt.gains)
    print(f"  offline on the wrong description: {dict(zip(r_wrong.gain_names, r_wrong.gains))}; "
          f"optimum on the true one: {dict(zip(r_opt.gain_names, r_opt.gains))}", file=sys.stderr, flush=True)

    iterations = args.episodes - 1 - 2 * args.confirm
    angle = ep.angle_deg
    # In lockstep on the plant's /clock (as make demo): on the wall clock the four 500 Hz Python
    # processes overran these two cores, the plant gave up ~100 times a minute on catching up, and
    # the lowering before the stop lost simulated time - it ended 28.5-32.6 deg with one and the
    # same lever, and the stop cost's final angle (0.3 deg free) swung the same gains' live J/J_ol
    # from 0.14 to 17 (--real-time runs it so, to see that).
    sim = [] if args.real_time else ["use_sim_time:=true"]
    plant = node("hydrodamp_plant.plant_node", "machine:=excavator", f"load_kg:={ep.load}", f"initial_deg:=[{angle}]",
                 *([] if args.real_time else ["clock:=sim", "lockstep:=true", "lockstep_estimator:=true"]))
    # the schedule is over load and angle: without the estimator's load and angles the controller
    # stays in its fallback and every episode is the open loop (J/J_ol 0.999 whatever the gains)
    est = node("hydrodamp_estimator.estimator_node", "machine:=excavator", *sim)
    ctl = node("hydrodamp_controller.controller_node", "machine:=excavator", f"schedule:={sched_path}",
               "commissioning:=true", "allow_flagged_gains:=true", "recovery_hold_s:=0.1", "recovery_ramp_s:=0.1", *sim)
    out = tmp / "live"
    try:
        r = subprocess.run([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(config_dir() / "tuning_excavator.yaml"),
                            "--points", f"^{args.point}$", "--out", str(out), "--from", str(sched_path), "--hold-enable",
                            "--iterations", str(iterations), "--confirm", str(args.confirm),
                            "--angle-topic", "/hydrodamp/joint_states", *([] if args.real_time else ["--sim-time"]),
                            *([] if args.dither is None else ["--dither", str(args.dither)])],
                           capture_output=True, text=True, timeout=3600)
    finally:
        stop(plant, est, ctl)
    print(r.stderr[-6000:], file=sys.stderr)
    if r.returncode != 0:
        raise SystemExit(f"tuner live failed ({r.returncode})")
    episodes, g_live = live_result(r.stderr, out, args.point, true_machine.section_names, plan)
    j_live = score(plan, true_machine, ep, g_live)
    print(f"episodes: {episodes}")
    print(f"j_offline_wrong: {j_wrong:.4f}")
    print(f"j_live: {j_live:.4f}")
    print(f"j_optimum: {j_opt:.4f}")
    print(f"offline_gap_pct: {100.0 * (j_wrong - j_opt) / j_opt:.1f}")
    print(f"live_gap_pct: {100.0 * (j_live - j_opt) / j_opt:.1f}")


if __name__ == "__main__":
    main()
