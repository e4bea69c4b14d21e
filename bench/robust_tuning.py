"""Robust against nominal tuning, scored on a machine of another structure than the description.

The machine is the second plant (hydrodamp_second_plant: notched progressive edges, a pilot with
play, hoses as three volumes, stick-slip, a flexible tip); the tuner knows only its first guess
(config/open_centre_boom_first_guess.yaml, 20-50 % off the data sheet) and each parameter's data-sheet
uncertainty (hydrodamp_tuner.calibration's priors: what ``hydrodamp calibrate`` hands on for a
parameter it cannot identify). The plan tuning_open_centre_boom is tuned twice, in-process with
``tuner offline``: on the first guess alone, and robustly over it and ``--draws`` descriptions
drawn from that uncertainty (hydrodamp_tuner.robust, the worst J / J_ol the cost). Both schedules
then damp the second plant's stops - a second at full lever raising or lowering, released - at
loads and angles on and between the schedule's points (0 / 400 kg at 35 deg), scored as
bench/rest_hold.py scores them: less ringing of the tip over 2.5 s than open loop, a stop whose
boom drifts or ends off the open loop's counting 0 (or what it rings more than the open loop, if
it does: a schedule that makes the machine worse must show).

    python bench/robust_tuning.py [--draws N] [--max-iterations N] [--jobs N]

Prints per schedule and stop ``<nominal|robust>_<stop>_reduction_pct``, per schedule ``..._min_pct``,
``..._mean_pct`` and ``..._stops_worse_than_open_loop``, the tuning times, and last ``robust_gain_min_pct``: the robust schedule's
smallest reduction minus the nominal's (goal >= 0: drawing from the uncertainty costs no stop).
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from rest_hold import stop_in_process, stops

from hydrodamp_common.config_files import read_yaml_extends, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_controller.supervisor import SupervisorConfig
from hydrodamp_second_plant.open_centre_boom import loop_plant
from hydrodamp_tuner.calibration import default_parameters
from hydrodamp_tuner.robust import Uncertainty, uncertainty_yaml

FIRST_GUESS = "open_centre_boom_first_guess"
LOADS, ANGLES = (0, 200, 400), (30, 35, 40)


def data_sheet_uncertainty(desc: Path) -> str:
    """uncertainty.yaml of the description's priors (every machine parameter the calibration declares)."""
    params = [p for p in default_parameters(read_yaml_extends(desc), []) if p.recording is None and p.prior is not None]
    sig = {p.path: Uncertainty(p.kind, p.prior if p.kind == "scale" else p.prior * p.step) for p in params}
    return uncertainty_yaml(sig, str(desc), "# the data sheet's uncertainty of each parameter (calibration's priors)\n")


def tune(out: Path, extra: list[str], args) -> tuple[Path, float]:
    cmd = [sys.executable, "-m", "hydrodamp_tuner.cli", "offline", "tuning_open_centre_boom", "--machine", FIRST_GUESS,
           "--out", str(out), "--jobs", str(args.jobs)] + extra
    if args.max_iterations:
        cmd += ["--max-iterations", str(args.max_iterations)]
    t0 = time.monotonic()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise SystemExit(f"tuner offline {' '.join(extra)}: exit {r.returncode}\n{r.stdout[-2000:]}")
    return out / "schedule.yaml", time.monotonic() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--draws", type=int, default=4, help="descriptions drawn for the robust schedule")
    ap.add_argument("--max-iterations", type=int, default=0, help="iterations per search (0: the plan's)")
    ap.add_argument("--jobs", type=int, default=2, help="tuner processes")
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="hydrodamp_robust_"))
    desc = resolve_config(FIRST_GUESS)
    unc = tmp / "uncertainty.yaml"
    unc.write_text(data_sheet_uncertainty(desc))
    print(f"tuning on {desc.name} alone, then over it and {args.draws} draws ({tmp})", file=sys.stderr)
    nominal, t_nom = tune(tmp / "nominal", [], args)
    robust, t_rob = tune(tmp / "robust", ["--uncertainty", str(unc), "--draws", str(args.draws)], args)
    machine = load_machine(desc)
    sup = SupervisorConfig(authority=0.3, slew_rate=20.0, recovery_hold_s=0.0, recovery_ramp_s=0.0)
    plant = loop_plant()
    all_stops = list(stops(LOADS, ANGLES))
    counted: dict[str, list[float]] = {}
    for tag, path in (("nominal", nominal), ("robust", robust)):
        schedule = load_schedule(path, machine.section_names)
        for n, (direction, load, angle) in enumerate(all_stops, 1):
            red, drift, final, _, why = stop_in_process(machine, schedule, plant, "boom", direction, load, angle, 1.0, sup)
            name = f"{tag}_{'raise' if direction > 0 else 'lower'}_{load:g}kg_{angle:g}deg"
            print(f"{name}_reduction_pct: {red:.1f}")
            print(f"[{tag} {n}/{len(all_stops)}] {name}: {red:.0f} % less ringing, drift {drift[1]:+.3f} deg, final "
                  f"{final:+.2f} deg off the open loop{' FAILS: ' + why if why else ''}", file=sys.stderr)
            # a stop that leaves the boom elsewhere counts no reduction, and one that rings more than
            # the open loop counts as the harm it does (a schedule that makes the machine worse shows)
            counted.setdefault(tag, []).append(min(red, 0.0) if why else red)
        print(f"{tag}_min_pct: {min(counted[tag]):.1f}")
        print(f"{tag}_mean_pct: {np.mean(counted[tag]):.1f}")
        print(f"{tag}_stops_worse_than_open_loop: {sum(c < 0.0 for c in counted[tag])} of {len(all_stops)}")
    print(f"nominal_tuning_s: {t_nom:.0f}")
    print(f"robust_tuning_s: {t_rob:.0f}")
    print(f"robust_gain_min_pct: {min(counted['robust']) - min(counted['nominal']):.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
