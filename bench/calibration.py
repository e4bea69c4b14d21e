"""Calibration proven on data nobody tuned to: a perturbed excavator as the "real" machine.

1. The "real" machine: config/excavator.yaml with eight of the calibration's parameters off by 25 %
   (bulk modulus, both line volumes, both metering areas, the supply edge's overlap, the spool's
   bandwidth, the cylinder's friction) - its numbers are known to this script only.
2. Two bags of it, recorded in-process (hydrodamp_bringup.simulated_bag, sensor noise on): the
   open-loop session ``excavator_calibration`` of config/cycles.yaml with 120 kg and with 450 kg in
   the bucket (the loads are not given to the calibration either).
3. ``hydrodamp calibrate``'s core from the nominal description, every default parameter.
4. The excavator plan's points (``--points``) tuned in-process three times - on the calibrated
   description, on the real one, on the nominal one - and each schedule evaluated on the real
   machine: J/J_ol averaged over the points.

Prints each parameter's error, ``param_error_max_pct`` (the identified machine parameters and the
recordings' loads), ``offset_error_bar``, ``residual_to_noise`` (the worst signal's residual RMS over
its sensor's noise), ``j_true`` / ``j_calibrated`` / ``j_nominal``, ``nominal_gap_pct``, and last
``schedule_gap_pct``: how much more the calibrated description's schedule leaves on the real machine
than the schedule tuned on the real machine itself (100 (J_cal - J_true) / J_true).

    python bench/calibration.py [--points REGEX] [--max-iterations N] [--max-evaluations N] [--jobs 2]
"""
from __future__ import annotations

import argparse
import copy
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from hydrodamp_bringup.simulated_bag import record
from hydrodamp_common.config_files import config_dir, read_yaml_extends
from hydrodamp_common.description import load_machine, machine_from_data
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_tuner import calibration as C
from hydrodamp_tuner.calibrate_cli import read_recording
from hydrodamp_tuner.offline import evaluate_schedule, tune_point
from hydrodamp_tuner.plan import load_plan, select_episodes
from hydrodamp_tuner.results import schedule_from_results

PERTURBATION = {
    "fluid.bulk_modulus_p0_pa": 1.25,
    "sections.boom.line_raise.volume_l": 1.25,
    "sections.boom.line_lower.volume_l": 0.75,
    "sections.boom.valve.supply_to_workport.max_area_mm2": 0.75,
    "sections.boom.valve.workport_to_tank.max_area_mm2": 1.25,
    "sections.boom.valve.supply_to_workport.start": 1.25,
    "sections.boom.valve.spool_frequency_hz": 0.75,
    "sections.boom.cylinder.viscous_friction_n_s_m": 1.25,
}
LOADS = {"session_120kg": 120.0, "session_450kg": 450.0}


def tune_schedule(plan, path: Path, regex: str, ex) -> object:
    p = replace(plan, machine=str(path))
    eps = select_episodes(p, regex)
    futures = [ex.submit(tune_point, p, ep) for ep in eps]
    results = [f.result() for f in futures]
    machine = load_machine(path)
    return schedule_from_results(p, machine.section_names, machine.name, results), eps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", default=r"^(stop_after_lower_45|stop_after_raise_25)_(0|500)kg$",
                    help="the excavator plan's points tuned and compared")
    ap.add_argument("--max-iterations", type=int, default=0, help="iterations per search (0: the plan's)")
    ap.add_argument("--max-evaluations", type=int, default=40, help="the calibration's solver iterations")
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    t0 = time.monotonic()
    base = config_dir() / "excavator.yaml"
    data = read_yaml_extends(base)
    real = copy.deepcopy(data)
    for path, f in PERTURBATION.items():
        C.set_value(real, path, C.get_value(real, path) * f)
    tmp = Path(tempfile.mkdtemp(prefix="hydrodamp_calibration_"))
    nominal_machine = load_machine(base)
    prof = load_profiles(config_dir() / "cycles.yaml")["excavator_calibration"]
    recs = []
    for i, (name, load) in enumerate(LOADS.items()):
        d = copy.deepcopy(real)
        C.set_value(d, "load.mass_kg", load)
        record(machine_from_data(d), prof, tmp / name, seed=11 + i)
        recs.append(read_recording(tmp / name, nominal_machine))
    print(f"recorded {len(recs)} bags of {prof.duration:g} s", file=sys.stderr)

    params = C.default_parameters(data, recs)
    with ProcessPoolExecutor(args.jobs) as ex:
        def progress(n, cost, x):
            if n % 25 == 0:
                print(f"  calibration: {n} simulations, best cost {cost:.4g}", file=sys.stderr, flush=True)
        fit = C.calibrate(data, recs, params, ex, progress, args.max_evaluations)
    t_cal = time.monotonic() - t0
    errors = {}
    for p in params:
        true = LOADS[p.recording] if p.recording else C.get_value(real, p.path)
        got = fit.values[p.name]
        if p.kind == "offset" and p.recording is None:
            print(f"offset_error_bar: {got - true:.4f}")
            continue
        errors[p.name] = 100.0 * (got - true) / true
        flag = "" if fit.identifiable[p.name] else f"  (not identified: {fit.why_not[p.name]})"
        print(f"error_pct {p.name}: {errors[p.name]:+.2f}{flag}")
    identified = [abs(e) for n, e in errors.items() if fit.identifiable[n]]
    if not identified:
        raise SystemExit("nothing was identified: this would not measure a calibration")
    print(f"identified_parameters: {len(identified)} of {len(errors)}")
    print(f"calibration_s: {t_cal:.0f}")
    print(f"param_error_max_pct: {max(identified):.2f}")
    print(f"residual_to_noise: {max(fit.residual_after.values()):.3f}")

    # the descriptions as files: the tuner's plans name their machine by path
    real_path = tmp / "excavator_real.yaml"
    real_path.write_text(yaml.safe_dump(real, sort_keys=False))
    cal_path = tmp / "excavator_calibrated.yaml"
    cal_path.write_text(C.calibrated_description(str(base), fit))
    plan = load_plan(config_dir() / "tuning_excavator.yaml")
    if args.max_iterations:
        plan = replace(plan, max_iterations=args.max_iterations, min_iterations=min(plan.min_iterations, args.max_iterations))
    scheds = {}
    with ProcessPoolExecutor(args.jobs) as ex:
        for name, path in (("true", real_path), ("calibrated", cal_path), ("nominal", base)):
            scheds[name], eps = tune_schedule(plan, path, args.points, ex)
            print(f"  tuned on the {name} description ({len(eps)} points)", file=sys.stderr, flush=True)
    real_plan = replace(plan, machine=str(real_path))
    eps = select_episodes(real_plan, args.points)
    j = {}
    for name, sched in scheds.items():
        ev = evaluate_schedule(real_plan, sched, eps)
        j[name] = float(np.mean([e.cost / e.open_loop_cost for e in ev]))
        print(f"j_{name}: {j[name]:.4f}")
    print(f"bench_s: {time.monotonic() - t0:.0f}")
    print(f"nominal_gap_pct: {100.0 * (j['nominal'] - j['true']) / j['true']:.1f}")
    print(f"schedule_gap_pct: {100.0 * (j['calibrated'] - j['true']) / j['true']:.1f}")


if __name__ == "__main__":
    main()
