#!/usr/bin/env python3
"""The whole commissioning path on a machine the suite has no model of, from its first guess.

The machine is the second plant (hydrodamp_second_plant: notched progressive edges, a pilot with
play, hoses as three volumes, stick-slip, a flexible tip); the path starts from its data-sheet
description (config/open_centre_boom_first_guess.yaml, 20-50 % off) as docs/commissioning.md walks
it:

1. ``hydrodamp valve-test`` live over ROS on the plant's node in real time (the test holds the
   enable; ``--write-description`` the tested description);
2. open-loop bags in-process: the session ``open_centre_boom_calibration`` at two loads for the fit
   and one between them held back as the check;
3. ``hydrodamp calibrate`` with ``--valve-test``, the known loads and ``--check``;
4. ``tuner offline --uncertainty`` on the description the calibration hands on, robustly over
   ``--draws`` descriptions drawn from its uncertainty;
5. ``tuner stability`` on the schedule;
6. deployed with the authority ramped up (0.1, 0.2, then the plan's 0.3);
7. ``tuner live --method gp`` over ROS on the plant's node in real time, on the ``--live-points``
   stops that ring most on the plant by the plan's cost (the default: all four of the plan's), each
   from the schedule the one before wrote (at most ``--episodes`` episodes each).

After every step that changes what runs on the machine, each stop - a second at full lever raising or
lowering, released, at 0 / 200 / 400 kg and 30 / 35 / 40 deg: the schedule's points and loads and
angles between and beyond them - is run in-process on the plant with what the machine would run then,
against open loop (bench/rest_hold.py's stop_in_process): ``<step>_<stop>_reduction_pct``, the
tip's ringing over 2.5 s after the release, less than open loop. A reduction counts only where the boom
stays put: a stop that drifts more than DRIFT_BOUND_DEG over the seconds after it (and more than the
open loop), or ends more than performance.FINAL_BOUND_DEG off the open loop's, counts as 0 - or as
what it rings more than open loop, if it does, so a step that makes the machine worse shows.
``uncalibrated`` is the reference: the plan tuned on the first guess alone (nominal), the controller on
the first guess.

Figures: ``threshold_error_max`` (the live valve test's thresholds against the plant's edges on the
same ramps in-process, hydrodamp_second_plant.edge_flows; normalised current, goal <= 0.02),
``heldout_residual_ratio`` (the check bag's residual RMS, calibrated / first guess, from
calibration.md; goal < 1; 1 if the calibration identified nothing), ``params_identified`` and
``param_error_max_pct`` (the identified parameters that exist in both plants, against the plant's
own values; 0 over none), ``schedule_gain_vs_uncalibrated_pct`` (the path's smallest counted
reduction minus the uncalibrated schedule's; goal >= 0), ``live_share_of_grid_best`` (sum of J_start -
J_live over the live points against the sum of J_start - J_grid, J in-process on the plant with a
stop's final offset judged from the release as ``tuner live`` judges it, the grid
``--grid`` x ``--grid`` over the plan's gain bounds; goal >= 0.5), ``path_s``, and last
``commissioning_path_min_pct``: the smallest counted reduction after a stop at the end of the path
(goal >= 60).

    python bench/commissioning.py [--seconds N] [--draws 2] [--max-iterations 40] [--live-points 4] [--episodes 30]

``--seconds N`` under 600: a short run (one valve-test repeat, three solver and tuner iterations,
one draw, one live point of 12 episodes, a 3 x 3 grid, the stops at 35 deg).
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", "96")

import numpy as np
from rest_hold import stop_in_process, stops
from valve_test import errors, ramp_truth

from hydrodamp_bringup.simulated_bag import record
from hydrodamp_common.config_files import config_dir, read_yaml, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_controller.gain_schedule import DIRECTIONS, load_schedule
from hydrodamp_controller.supervisor import SupervisorConfig
from hydrodamp_second_plant.open_centre_boom import BoomParams, OpenCentreBoom, loop_plant
from hydrodamp_tuner.calibration import get_value
from hydrodamp_tuner.costs import judged_from_t1
from hydrodamp_tuner.live import start_gains
from hydrodamp_tuner.offline import EpisodeScorer
from hydrodamp_tuner.plan import load_plan
from hydrodamp_tuner.valve_test import RampSettings
from node_procs import live_result, node, stop

FIRST_GUESS = "open_centre_boom_first_guess"
PLAN = "tuning_open_centre_boom"
SESSION = "open_centre_boom_calibration"
FIT_LOADS, CHECK_LOAD = (100.0, 400.0), 250.0
VALVE_TEST_LOAD = 300.0
LOADS, ANGLES = (0, 200, 400), (30, 35, 40)
DRIFT_BOUND_DEG = 0.2          # the "boom stays put": no drift beyond this after the stop
AUTHORITY_RAMP = (0.1, 0.2)    # deployed at these before the plan's 0.3


def plant_truth(p: BoomParams) -> dict[str, float]:
    """The description's parameters that the plant has as such, at the plant's values: the edges
    that carry the load (P->A raising, A->T lowering), the spool's bandwidth, the oil between valve
    and cylinder per port (the workport's volume and the hose's) and the link with what it carries.
    The oil's modulus (the plant's is beta(p) of oil, hose and air) and the friction (stick-slip)
    have no one value in the plant and are left out."""
    hose_l = math.pi / 4 * (p.hose_diameter_mm * 1e-3) ** 2 * p.hose_length_m * 1e3
    b = "sections.boom"
    return {f"{b}.valve.supply_to_workport.max_area_mm2": p.raise_in.area_mm2,
            f"{b}.valve.workport_to_tank.max_area_mm2": p.lower_out.area_mm2,
            f"{b}.valve.spool_frequency_hz": p.spool_hz,
            f"{b}.line_raise.volume_l": p.port_volume_l + hose_l,
            f"{b}.line_lower.volume_l": p.port_volume_l + hose_l,
            f"{b}.link.mass_kg": p.boom_mass_kg + p.tip_mass_kg}


def run(cmd: list[str], what: str, ok=(0,), timeout: float = 3600.0) -> subprocess.CompletedProcess:
    print(f"$ {' '.join(cmd[2:] if cmd[:2] == [sys.executable, '-m'] else cmd)}", file=sys.stderr, flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
    if r.returncode not in ok:
        raise SystemExit(f"{what}: exit {r.returncode}\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}")
    return r


class Stops:
    """Every stop of the path scored in-process on the plant, the open loops run once."""

    def __init__(self, loads, angles):
        self.all = list(stops(loads, angles))
        self.plant = loop_plant()
        self.open_loops: dict = {}
        self.counted: dict[str, list[float]] = {}

    def score(self, step: str, machine, schedule, authority: float = 0.3) -> list[float]:
        sup = SupervisorConfig(authority=authority, slew_rate=20.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
        counted = []
        for direction, load, angle in self.all:
            red, drift, final, _, why = stop_in_process(machine, schedule, self.plant, "boom", direction, load, angle,
                                                        1.0, sup, open_loops=self.open_loops)
            if abs(drift[1]) > max(DRIFT_BOUND_DEG, abs(drift[0])):
                why = "; ".join(w for w in (why, f"drifts {drift[1]:+.2f} deg after the stop") if w)
            name = f"{'raise' if direction > 0 else 'lower'}_{load:g}kg_{angle:g}deg"
            print(f"{step}_{name}_reduction_pct: {red:.1f}")
            print(f"  [{step}] {name}: {red:.0f} % less ringing, drift {drift[1]:+.3f} deg, final {final:+.2f} deg off "
                  f"the open loop{' - counts ' + format(min(red, 0.0), '.0f') + ': ' + why if why else ''}",
                  file=sys.stderr, flush=True)
            counted.append(min(red, 0.0) if why else red)
        self.counted[step] = counted
        print(f"{step}_min_pct: {min(counted):.1f}")
        print(f"{step}_mean_pct: {np.mean(counted):.1f}")
        print(f"{step}_stops_worse_than_open_loop: {sum(c < 0.0 for c in counted)} of {len(counted)}", flush=True)
        return counted


def valve_test(tmp: Path, first_guess: Path, settings: RampSettings, extra: list[str]) -> tuple[Path, Path, float]:
    """Step 1, live: the tested description, valve_test.yaml and the largest threshold error."""
    boom = node("hydrodamp_second_plant.boom_node", f"load_kg:={VALVE_TEST_LOAD}")
    tested = tmp / "boom_tested.yaml"
    try:
        run([sys.executable, "-m", "hydrodamp_tuner.valve_test_cli", "--machine", str(first_guess), "--hold-enable",
             "--out", str(tmp / "valve_test"), "--write-description", str(tested)] + extra, "hydrodamp valve-test",
            timeout=900)
    finally:
        stop(boom)
    result = tmp / "valve_test" / "valve_test.yaml"
    th = read_yaml(result)["thresholds"]
    summary = {d: {k: SimpleNamespace(mean=th[d][k]["mean"], spread=th[d][k]["spread"]) for k in ("first_flow", "motion")}
               for d in ("raise", "lower")}
    _, truth = ramp_truth(BoomParams(), VALVE_TEST_LOAD, settings)
    err = errors(summary, truth)
    for d, e in err.items():
        print(f"valve_test_{d}_first_flow_error: {e['first_flow']:.4f}")
        print(f"valve_test_{d}_motion_error: {e['motion']:.4f}")
    return tested, result, max(max(e["first_flow"], e["motion"]) for e in err.values())


def bags(tmp: Path, tested: Path) -> tuple[list[Path], Path]:
    """Step 2, in-process: the session at the fit loads and at the check load."""
    machine = load_machine(tested)
    prof = load_profiles(config_dir() / "cycles.yaml")[SESSION]
    angle = math.degrees(prof.initial_angles["boom"])
    paths = []
    for k, load in enumerate(FIT_LOADS + (CHECK_LOAD,)):
        path = tmp / "bags" / f"session_{'abc'[k]}"
        plant = OpenCentreBoom(replace(BoomParams(), load_kg=load, initial_deg=angle), seed=20 + k)
        record(machine.with_load(load), prof, path, plant=plant)
        paths.append(path)
    return paths[:-1], paths[-1]


def calibrate(tmp: Path, tested: Path, result: Path, fit: list[Path], check: Path, evaluations: int):
    """Step 3: (the description to tune on, uncertainty.yaml, the check's residual ratio, the identified
    parameters' largest error against the plant, their number)."""
    out = tmp / "calibration"
    r = run([sys.executable, "-m", "hydrodamp_tuner.calibrate_cli", *map(str, fit), "--machine", str(tested),
             "--loads-kg", ",".join(f"{x:g}" for x in FIT_LOADS), "--check", str(check),
             "--check-loads-kg", f"{CHECK_LOAD:g}", "--valve-test", str(result), "--out", str(out),
             "--max-evaluations", str(evaluations), "--jobs", "2", "--force"], "hydrodamp calibrate", ok=(0, 3))
    report = (out / "calibration.md").read_text()
    m = re.search(r"residual calibrated / description (\d+\.\d+)", report)
    ratio = float(m.group(1)) if m else math.nan
    unc = out / "uncertainty.yaml"
    tune_on = Path(read_yaml(unc)["description"])
    written = r.returncode == 0 and tune_on != tested.resolve()
    fitted = read_yaml(tune_on)          # the calibrated file holds only the identified keys
    truth = plant_truth(BoomParams())
    errs = []
    for key, value in truth.items():
        try:
            v = float(get_value(fitted, key))
        except ConfigError:
            continue                      # not identified: not in the calibrated file
        if written:
            errs.append(100.0 * abs(v - value) / abs(value))
    print(f"calibration: {'written' if written else 'refused' if r.returncode == 3 else 'nothing identified'}; "
          f"tuning on {tune_on.name}", file=sys.stderr)
    return tune_on, unc, ratio, (max(errs) if errs else 0.0), len(errs)


def tune(out: Path, desc: Path, extra: list[str], iterations: int) -> Path:
    cmd = [sys.executable, "-m", "hydrodamp_tuner.cli", "offline", PLAN, "--machine", str(desc), "--out", str(out),
           "--jobs", "2"] + extra
    if iterations:
        cmd += ["--max-iterations", str(iterations)]
    run(cmd, "tuner offline")
    return out / "schedule.yaml"


def stops_by_cost(plan, machine, schedule) -> list:
    """The schedule's stop points, most ringing on the plant first (J / J_ol in-process, the plan's
    cost): (episode, its scorer, J / J_ol)."""
    out = []
    motion = {d: t for d, t in schedule.tables[plan.section].items() if d in DIRECTIONS}
    for ep in plan.episodes:
        if ep.at_rest:
            scorer = EpisodeScorer(plan, machine, ep, motion, plant=loop_plant())
            j = scorer(np.asarray(start_gains(plan, schedule, ep), float)) / scorer.open_loop_cost
            print(f"  {ep.name}: J/J_ol {j:.3f} on the plant", file=sys.stderr)
            out.append((ep, scorer, j))
    return sorted(out, key=lambda x: -x[2])


def live_point(tmp: Path, desc: Path, sched_path: Path, ep, episodes: int, confirm: int, k: int) -> tuple[Path, str, list]:
    """``tuner live --method gp`` on one point over ROS, from ``sched_path``: (the schedule it wrote,
    its episode count, the written gains)."""
    plan = load_plan(config_dir() / f"{PLAN}.yaml")
    out = tmp / f"live_{k}"
    boom = node("hydrodamp_second_plant.boom_node", f"load_kg:={ep.load}", f"initial_deg:={ep.angle_deg}")
    est = node("hydrodamp_estimator.estimator_node", f"machine:={desc}")
    ctl = node("hydrodamp_controller.controller_node", f"machine:={desc}", f"schedule:={sched_path}",
               "commissioning:=true", "allow_flagged_gains:=true", "recovery_hold_s:=0.1", "recovery_ramp_s:=0.1",
               "input_timeout_s:=0.2")
    try:
        r = run([sys.executable, "-m", "hydrodamp_tuner.cli", "live", str(config_dir() / f"{PLAN}.yaml"),
                 "--points", f"^{ep.name}$", "--out", str(out), "--from", str(sched_path), "--hold-enable",
                 "--method", "gp", "--prior-machine", str(desc), "--iterations", str(episodes - 1 - 2 * confirm),
                 "--confirm", str(confirm), "--angle-topic", "/hydrodamp/joint_states"], "tuner live")
    finally:
        stop(boom, est, ctl)
    print("\n".join(line for line in r.stderr.splitlines() if line.startswith(ep.name)), file=sys.stderr)
    n, g_live = live_result(r.stderr, out, ep.name, load_machine(desc).section_names, plan)
    return out / "schedule.yaml", n, g_live


def live_tune(tmp: Path, desc: Path, sched_path: Path, points: int, episodes: int, confirm: int, grid: int):
    """Step 7: the ``points`` stops that ring most on the plant, each tuned live from the schedule the
    one before wrote: (the last schedule, the share of the grid's best over them: the improvement
    live over the improvement the grids found, summed)."""
    plan = replace(load_plan(config_dir() / f"{PLAN}.yaml"), machine=str(desc))
    # scored as the live episodes are (a stop's end from its release), or the share would compare
    # the live search's own cost with another one
    plan = replace(plan, episodes=[replace(e, cost=judged_from_t1(e.cost)) for e in plan.episodes])
    machine = load_machine(desc)
    ranked = stops_by_cost(plan, machine, load_schedule(sched_path, machine.section_names, allow_flagged=True))
    found = room = 0.0
    for k, (ep, scorer, j_start) in enumerate(ranked[:points], 1):
        print(f"live point {k}/{points}: {ep.name} (J/J_ol {j_start:.3f}); grid {grid} x {grid} in-process",
              file=sys.stderr, flush=True)

        def J(g) -> float:
            return scorer(np.asarray(g, float)) / scorer.open_loop_cost
        j_grid = min(J(g) for g in itertools.product(*[np.linspace(b.lower, b.upper, grid) for b in plan.gains]))
        sched_path, n, g_live = live_point(tmp, desc, sched_path, ep, episodes, confirm, k)
        j_live = J(g_live)
        print(f"live_{ep.name}_episodes: {n}")
        print(f"live_{ep.name}_j_start: {j_start:.4f}")
        print(f"live_{ep.name}_j_written: {j_live:.4f}")
        print(f"live_{ep.name}_j_zero_gains: {J(np.zeros(len(plan.gains))):.4f}")
        print(f"live_{ep.name}_j_grid_best: {j_grid:.4f}")
        found += j_start - j_live
        room += max(j_start - j_grid, 0.0)
    share = found / room if room > 1e-6 else float(found >= -1e-9)
    return sched_path, share


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=0.0, help="under 600: the short run")
    ap.add_argument("--draws", type=int, default=2, help="descriptions drawn for the robust tuning")
    ap.add_argument("--max-iterations", type=int, default=40, help="iterations per search of the offline tuner")
    ap.add_argument("--evaluations", type=int, default=20, help="the calibration's solver iterations")
    ap.add_argument("--live-points", type=int, default=4, help="stop points tuned live, the most ringing first")
    ap.add_argument("--episodes", type=int, default=30, help="live episodes per point in all")
    ap.add_argument("--confirm", type=int, default=2, help="the live result's confirmation re-runs")
    ap.add_argument("--grid", type=int, default=9, help="grid points per gain of the live point's baseline")
    a = ap.parse_args(argv)
    short = 0.0 < a.seconds < 600.0
    settings = RampSettings(repeats=3, start_current=0.12, ramp_rate=0.03, settle_s=2.0)
    if short:
        a.draws, a.max_iterations, a.evaluations, a.live_points, a.episodes, a.confirm, a.grid = 1, 3, 3, 1, 12, 1, 3
        settings = replace(settings, repeats=1)
    vt_args = ["--repeats", str(settings.repeats), "--start-current", f"{settings.start_current:g}",
               "--ramp-rate", f"{settings.ramp_rate:g}", "--settle-s", f"{settings.settle_s:g}"]
    tmp = Path(tempfile.mkdtemp(prefix="hydrodamp_commissioning_"))
    first_guess = resolve_config(FIRST_GUESS)
    t0 = time.monotonic()

    def step(name: str) -> None:
        print(f"\n== {name} ({time.monotonic() - t0:.0f} s, {tmp})", file=sys.stderr, flush=True)

    path = Stops(LOADS, (35,) if short else ANGLES)
    step("uncalibrated: the plan tuned on the first guess alone")
    uncal = tune(tmp / "uncalibrated", first_guess, [], a.max_iterations)
    fg = load_machine(first_guess)
    path.score("uncalibrated", fg, load_schedule(uncal, fg.section_names))

    step("1 valve test, live")
    tested, vt_result, threshold_error = valve_test(tmp, first_guess, settings, vt_args)
    m_tested = load_machine(tested)
    path.score("valve_test", m_tested, load_schedule(uncal, m_tested.section_names))

    step("2 open-loop bags, 3 calibrate with the held-back bag")
    fit, check = bags(tmp, tested)
    desc, unc, ratio, param_err, n_ident = calibrate(tmp, tested, vt_result, fit, check, a.evaluations)
    m_desc = load_machine(desc)
    if desc != tested.resolve():
        path.score("calibrated", m_desc, load_schedule(uncal, m_desc.section_names))

    step("4 robust offline tuning")
    robust = tune(tmp / "robust", desc, ["--uncertainty", str(unc), "--draws", str(a.draws)], a.max_iterations)
    sched = load_schedule(robust, m_desc.section_names)

    step("5 stability check")
    r = run([sys.executable, "-m", "hydrodamp_tuner.cli", "stability", str(robust), "--machine", str(desc),
             "--out", str(tmp / "stability")], "tuner stability", ok=(0, 1))
    m = re.search(r"flagged_points: (\d+)", r.stdout)
    print(f"stability_flagged_points: {m.group(1) if m else 0}")

    step("6 deployed, authority ramped")
    for auth in AUTHORITY_RAMP:
        path.score(f"deployed_authority_{auth:g}", m_desc, sched, authority=auth)
    path.score("robust_tuned", m_desc, sched)

    step("7 live fine-tuning")
    live_sched, share = live_tune(tmp, desc, robust, a.live_points, a.episodes, a.confirm, a.grid)
    final = path.score("live_tuned", m_desc, load_schedule(live_sched, m_desc.section_names))

    print(f"threshold_error_max: {threshold_error:.4f}")
    print(f"heldout_residual_ratio: {ratio:.3f}")
    print(f"params_identified: {n_ident}")
    print(f"param_error_max_pct: {param_err:.1f}")
    print(f"schedule_gain_vs_uncalibrated_pct: {min(final) - min(path.counted['uncalibrated']):.1f}")
    print(f"live_share_of_grid_best: {share:.2f}")
    print(f"path_s: {time.monotonic() - t0:.0f}")
    print(f"commissioning_path_min_pct: {min(final):.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
