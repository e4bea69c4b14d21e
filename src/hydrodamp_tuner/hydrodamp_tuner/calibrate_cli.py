"""``hydrodamp calibrate``: fit a machine description to recorded open-loop motions.

Each bag (the recorder's, of the machine moved open loop: lever steps and stops, any load) is
replayed through the simulator - its valve currents from ``/hydrodamp/valve/command`` (the lever on
``/hydrodamp/operator/joy`` if the bag has no valve command), from rest at the first angle reading -
and the description's uncertain parameters are fitted on the workport and supply pressures and the
angle sensors, each pulled towards the description's value by its data-sheet uncertainty (a MAP fit;
``--no-prior``: the recordings alone), the residuals weighed by their own spread and correlation
(hydrodamp_tuner.calibration: which parameters, how, and what "identified" means: a 1-sigma from the
fit and from a block bootstrap over the recordings' motions, the larger counting).

Writes into ``--out``:

- ``<description>_calibrated.yaml``: ``extends:`` the original with only the identified keys;
- ``calibration.md``: each parameter with its original and fitted value, its prior and its
  1-sigma (the fit's and the bootstrap's), the ones the data cannot identify and why, each recording's load, the residual RMS per signal before and after
  (in units of the sensor's noise: 1.0 is as good as the sensor);
- ``<bag>.png``: measured against simulated before and after, per bag;
- ``uncertainty.yaml``: each machine parameter's 1-sigma about the description to tune on (the
  calibrated one if written, else the original), for ``tuner offline --uncertainty``
  (hydrodamp_tuner.robust).

``--check BAG ...``: bags held back from the fit (another load, another motion). The description as
it would be written must predict them better than the original (their residual RMS over every
signal, each one's load fitted from its statics on both alike unless ``--check-loads-kg`` gives
it), ring after their stops no further from them (frequency and damping ratio,
hydrodamp_tuner.ringing), and a check bag's known load must hold the boom where the calibrated description's statics
need it (within 15 % of the rated load); if not, nothing but the report and the plots is written
and the command exits 3 with the reason: a fit that explains its own bags with wrong parameters (a
model of another structure than the machine) is not passed on to the tuner.

``--valve-test FILE``: the ``valve_test.yaml`` of ``hydrodamp valve-test`` on this machine. The
overlaps it measured (the edges' ``start``) stay fixed - a threshold the valve test read off the
machine directly is not left to a fit that can trade it against a structure the model lacks - and
the description must hold them (calibrate the one ``valve-test --write-description`` wrote).

Ctrl-C stops the search and writes the best parameters met so far.

    hydrodamp calibrate BAG [BAG ...] --machine excavator --out out/calibration [--check BAG ...]

Exit code: 0 written; 1 the run failed or was interrupted; 2 bad input; 3 refused: the calibrated
description does not predict the check bags better than the original, or a check bag's known load
does not hold the boom where its statics need.
"""
from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from hydrodamp_bags.reader import read_messages
from hydrodamp_bags.reader import topics as bag_topics
from hydrodamp_common import cli
from hydrodamp_common.config_files import read_yaml_extends, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import CalibrationError, ConfigError
from hydrodamp_common.topics import (
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SUPPLY_PRESSURE,
    VALVE_COMMAND,
)
from hydrodamp_tuner.calibration import (
    RING_F_REL,
    RING_ZETA,
    Check,
    Fit,
    Recording,
    apply,
    calibrate,
    calibrated_description,
    check,
    default_parameters,
    select,
    simulate,
    tuning_uncertainty,
    written_x,
)
from hydrodamp_tuner.robust import Uncertainty, uncertainty_yaml

EXIT_REFUSED = 3

COMMAND = VALVE_COMMAND.pattern
JOY = OPERATOR_JOY.pattern
ANGLES = JOINT_STATES.pattern
SUPPLY = SUPPLY_PRESSURE.pattern
REST_SAMPLES = 25          # the first samples that give the initial angles (at rest)


def read_recording(bag: str | Path, machine, load_kg: float | None = None) -> Recording:
    """A bag's sensors on the first section's raise-pressure grid, and the valve currents held over
    each sample (the last command logged before the sample's step began).

    Raises:
        ConfigError: no such bag, or one without the pressures or any valve current."""
    bag = Path(bag)
    names = machine.section_names
    angle_names = [s.joint.angle_name for s in machine.sections]
    p_topics = {}
    for k, n in enumerate(names):
        p_topics[PRESSURE_RAISE.name(section=n)] = ("raise", k)
        p_topics[PRESSURE_LOWER.name(section=n)] = ("lower", k)
    rows = {"raise": [[] for _ in names], "lower": [[] for _ in names], "supply": [], "angles": [], "cmd": [], "joy": []}
    have = set(bag_topics(bag))
    missing = [t for t in p_topics if t not in have]
    if missing:
        raise ConfigError("bag", str(bag), f"has no {missing[0]} (the workport pressures of {machine.name})")
    want = set(p_topics) | {COMMAND, JOY, ANGLES, SUPPLY}
    for topic, t_log, m in read_messages(bag, want):
        if topic == COMMAND:
            rows["cmd"].append((t_log * 1e-9, list(m.data)))
            continue
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        if topic in p_topics:
            side, k = p_topics[topic]
            rows[side][k].append((t, m.fluid_pressure))
        elif topic == SUPPLY:
            rows["supply"].append((t, m.fluid_pressure))
        elif topic == JOY:
            rows["joy"].append((t, list(m.axes)))
        elif topic == ANGLES:
            pos = dict(zip(m.name, m.position))
            if all(a in pos for a in angle_names):
                rows["angles"].append((t, [pos[a] for a in angle_names]))
    grid = np.array([t for t, _ in sorted(rows["raise"][0])])
    if len(grid) < 50:
        raise ConfigError("bag", str(bag), f"holds {len(grid)} pressure samples: too short to calibrate from")
    t0 = grid[0]
    dt = float(np.median(np.diff(grid)))

    def on_grid(samples):
        s = sorted(samples)
        return np.interp(grid, [a for a, _ in s], [b for _, b in s])
    p_wr = np.column_stack([on_grid(rows["raise"][k]) for k in range(len(names))])
    p_wl = np.column_stack([on_grid(rows["lower"][k]) for k in range(len(names))])
    p_s = on_grid(rows["supply"]) if rows["supply"] else None
    src = rows["cmd"] or rows["joy"]
    if not src:
        raise ConfigError("bag", str(bag), f"has neither {COMMAND} nor {JOY}: no valve current to replay")
    src = sorted(src, key=lambda row: row[0])
    ct = np.array([t for t, _ in src])
    cv = np.array([(list(v) + [0.0] * len(names))[:len(names)] for _, v in src], float)
    # the current applied over the step that ends at a sample: the last one logged before it began
    j = np.searchsorted(ct, grid - dt + 1e-6, side="right") - 1
    commands = np.where((j >= 0)[:, None], cv[np.maximum(j, 0)], 0.0)
    angles = None
    if rows["angles"]:
        a = sorted(rows["angles"])
        at = [x for x, _ in a]
        av = np.array([v for _, v in a])
        angles = np.column_stack([np.interp(grid, at, av[:, k]) for k in range(len(names))])
        init = {n: float(np.mean(av[:REST_SAMPLES, k])) for k, n in enumerate(names)}
    else:
        init = {s.name: s.joint.initial for s in machine.sections}
    return Recording(bag.name, grid - t0 + dt, commands, p_wr, p_wl, p_s, angles, init, load_kg)


def _plot(path: Path, rec: Recording, before, after, names: list[str]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = [("p_WR bar", lambda s, k: s.p_wr[:, k] / 1e5, True), ("p_WL bar", lambda s, k: s.p_wl[:, k] / 1e5, True)]
    if rec.angles is not None:
        rows.append(("angle deg", lambda s, k: np.degrees(s.angles[:, k]), True))
    n = len(names)
    fig, axes = plt.subplots(len(rows) + 1, n, figsize=(6.5 * n, 2.3 * (len(rows) + 1)), sharex=True, squeeze=False)
    for k, name in enumerate(names):
        for i, (label, get, _) in enumerate(rows):
            ax = axes[i, k]
            ax.plot(rec.t, get(rec, k), color="0.5", lw=0.8, label="measured")
            ax.plot(rec.t, get(before, k), "C3", lw=0.9, label="description")
            ax.plot(rec.t, get(after, k), "C0", lw=0.9, label="calibrated")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"{rec.name}: {name}")
        ax = axes[-1, k]
        ax.plot(rec.t, rec.commands[:, k], "k", lw=0.9)
        ax.set_ylabel("valve current")
        ax.set_xlabel("t s")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def refusal(checked: Check) -> str | None:
    """Why the calibrated description is not to be written after the held-out check, or None."""
    if not checked.ratio < 1.0:
        return (f"the calibrated description does not predict the check bags better than the original (residual "
                f"{checked.after['all']:.3g} against {checked.before['all']:.3g} noise units)")
    if checked.ringing_ratio > 1.0:
        return (f"the calibrated description rings after the check bags' stops further from them than the original "
                f"(frequency and decay {checked.after['ringing']:.3g} against {checked.before['ringing']:.3g} tolerances)")
    return checked.load_disagreement()


def _mode(m) -> str:
    return "no ringing" if m is None else f"{m.f_hz:.2f} Hz / {m.zeta:.3f}"


def report_text(fit: Fit, machine_name: str, source: str, recordings: list[Recording], seconds: float,
                checked: Check | None = None) -> str:
    lines = [f"# Calibration of {machine_name}", "",
             f"From {source}, {len(recordings)} recording(s): " + ", ".join(f"{r.name} ({r.t[-1]:.1f} s)" for r in recordings)
             + f"; {fit.evaluations} simulations in {seconds:.0f} s" + (" (interrupted: the best met so far)" if fit.interrupted else "") + ".",
             "", "| parameter | description | prior 1-sigma | fitted | 1-sigma fit | 1-sigma bootstrap | identified |",
             "|---|---|---|---|---|---|---|"]
    nan = math.nan
    for p in fit.parameters:
        n = p.name
        ok = "yes" if fit.identifiable.get(n) else f"no: {fit.why_not.get(n, '')}"
        prior = "-" if p.prior is None or not fit.prior else (f"{100 * p.prior:.0f} %" if p.kind == "scale" else f"{p.prior * p.step:.3g}")
        lines.append(f"| {n} | {fit.values0[n]:.6g} | {prior} | {fit.values[n]:.6g} | {fit.sigma_posterior.get(n, nan):.3g} "
                     f"| {fit.sigma_bootstrap.get(n, nan):.3g} | {ok} |")
    s_res, tau = fit.error_model
    if math.isfinite(tau):
        lines += ["", f"The residuals at the solution: RMS {s_res:.3g} sensor-noise units, correlated over {tau:.0f} samples "
                  f"({tau * recordings[0].dt:.2f} s): the fit weighs them as {s_res:.3g} noise units on every "
                  f"{tau:.0f}th sample."]
    lines += ["", "Residual RMS per signal, in units of the sensor's noise (1.0: as good as the sensor); ringing: the "
              f"frequency and damping ratio after each stop, in units of {100 * RING_F_REL:.0f} % and "
              f"{RING_ZETA:g}:", "",
              "| signal | description | calibrated |", "|---|---|---|"]
    for k in fit.residual_before:
        lines.append(f"| {k} | {fit.residual_before[k]:.3g} | {fit.residual_after.get(k, math.nan):.3g} |")
    not_id = [p.name for p in fit.parameters if not fit.identifiable.get(p.name)]
    lines += ["", "Not identified from these recordings (kept at the description's value): "
              + (", ".join(not_id) if not_id else "none") + ".", ""]
    if checked is not None:
        names = ", ".join(f"{n} ({checked.loads_before[n]:.0f} / {checked.loads_after[n]:.0f} kg)" for n in checked.loads_before)
        lines += [f"Held-out check on {names} (loads on the description / the calibrated one), "
                  "residual RMS in units of the sensor's noise:", "",
                  "| signal | description | calibrated |", "|---|---|---|"]
        for k in checked.before:
            lines.append(f"| {k} | {checked.before[k]:.3g} | {checked.after.get(k, math.nan):.3g} |")
        if any(checked.rings.values()):
            lines += ["", "Ringing after the check bags' stops (frequency / damping ratio of the load pressure):", "",
                      "| bag | stop | measured | description | calibrated |", "|---|---|---|---|---|"]
            for n, stops in checked.rings.items():
                for i, (m, b, a) in enumerate(stops, 1):
                    lines.append(f"| {n} | {i} | {_mode(m)} | {_mode(b)} | {_mode(a)} |")
        for n, fitted in checked.statics_after.items():
            lines.append(f"\n{n}: known load {checked.loads_after[n]:.0f} kg; the calibrated description's statics "
                         f"give {fitted:.0f} kg.")
        why = refusal(checked)
        verdict = ("is the original (nothing identified): written" if not written_x(fit).any()
                   else f"is NOT written (exit 3): {why}" if why else "predicts them better: written")
        lines += ["", f"The calibrated description {verdict}; residual calibrated / description {checked.ratio:.3f}.", ""]
    return "\n".join(lines)


def executor_for(jobs: int, scheduler: str):
    """A Dask cluster's executor (``--scheduler``), else processes on this PC (``--jobs`` > 1), else None."""
    if scheduler:
        from distributed import Client
        client = Client(scheduler)
        return client.get_executor(), client
    if jobs > 1:
        from concurrent.futures import ProcessPoolExecutor
        return ProcessPoolExecutor(jobs), None
    return None, None


def valve_test_fixed(data: dict, path: str | Path) -> list[str]:
    """The parameter names a valve test's result fixes (its section's two overlaps); a ConfigError
    naming the file where the result is malformed or the description does not hold its values."""
    from hydrodamp_common.config_files import read_yaml

    from .valve_test_cli import EDGES
    res = read_yaml(path)
    section = res.get("section")
    sec = next((s for s in data["sections"] if s.get("name") == section), None)
    if sec is None:
        raise ConfigError("section", section, "not a section of the description").at(str(path))
    names = []
    for direction, edge in EDGES.items():
        try:
            measured = res["thresholds"][direction]["motion"]["mean"]
        except (KeyError, TypeError):
            raise ConfigError(f"thresholds.{direction}.motion.mean", None, "missing").at(str(path)) from None
        if isinstance(measured, bool) or not isinstance(measured, (int, float)):
            raise ConfigError(f"thresholds.{direction}.motion.mean", measured, "the test found no onset: "
                              "nothing to fix").at(str(path))
        described = float(sec["valve"][edge]["start"])
        if abs(described - measured) > 1e-4:
            raise ConfigError("--valve-test", str(path), f"measured {edge} start {measured:g}, the description "
                              f"says {described:g}: calibrate the description `hydrodamp valve-test "
                              f"--write-description` wrote")
        names.append(f"sections.{section}.valve.{edge}.start")
    return names


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp calibrate", __doc__)
    ap.add_argument("bags", nargs="+", help="bag directories of open-loop motions")
    ap.add_argument("--machine", required=True, help="the description to calibrate: a name in config/ or a path")
    ap.add_argument("--out", default="out/calibration", help="directory of the calibrated description and the report")
    ap.add_argument("--params", nargs="*", default=None, metavar="NAME",
                    help="fit only the parameters whose name contains one of these (default: all of the declared set)")
    ap.add_argument("--loads-kg", default="", help="each bag's known load, comma-separated (default: fitted per bag)")
    ap.add_argument("--check", nargs="+", default=[], metavar="BAG",
                    help="bags held back from the fit that the calibrated description must predict better (exit 3 if not)")
    ap.add_argument("--check-loads-kg", default="", help="each check bag's known load, comma-separated (default: from its statics)")
    ap.add_argument("--valve-test", default="", metavar="FILE",
                    help="valve_test.yaml of `hydrodamp valve-test`: its overlaps stay fixed")
    ap.add_argument("--no-prior", action="store_true",
                    help="fit the recordings alone, without pulling each parameter towards its data-sheet value")
    ap.add_argument("--max-evaluations", type=int, default=40, help="solver iterations (each one Jacobian)")
    ap.add_argument("--jobs", type=int, default=max(1, os.cpu_count() or 1), help="processes for the Jacobian")
    ap.add_argument("--scheduler", default="", help="a Dask scheduler's address to run the simulations on (default: this PC)")
    ap.add_argument("--force", action="store_true", help="replace existing outputs")
    a = ap.parse_args(argv)

    def body() -> int:
        path = resolve_config(a.machine)
        machine = load_machine(path)
        if getattr(machine, "kind", "") == "wheel_loader":
            raise CalibrationError("hydrodamp calibrate fits crane-type descriptions (crane, excavator)")
        data = read_yaml_extends(path)
        loads = [float(v) for v in a.loads_kg.split(",")] if a.loads_kg else [None] * len(a.bags)
        if len(loads) != len(a.bags):
            raise ConfigError("--loads-kg", a.loads_kg, f"needs one load per bag ({len(a.bags)})")
        check_loads = [float(v) for v in a.check_loads_kg.split(",")] if a.check_loads_kg else [None] * len(a.check)
        if len(check_loads) != len(a.check):
            raise ConfigError("--check-loads-kg", a.check_loads_kg, f"needs one load per check bag ({len(a.check)})")
        both = {Path(b).resolve().name for b in a.bags} & {Path(b).resolve().name for b in a.check}
        if both:
            raise ConfigError("--check", sorted(both)[0], "is a bag of the fit too: hold it back from the fit")
        out = Path(a.out)
        desc_out = out / f"{path.stem}_calibrated.yaml"
        cli.refuse_existing(desc_out, a.force)
        fixed = valve_test_fixed(data, a.valve_test) if a.valve_test else []
        recs = [read_recording(b, machine, ld) for b, ld in zip(a.bags, loads)]
        checks = [read_recording(b, machine, ld) for b, ld in zip(a.check, check_loads)]
        params = [p for p in select(default_parameters(data, recs), a.params) if p.path not in fixed]
        if fixed:
            print(f"fixed by the valve test: {', '.join(fixed)}", file=sys.stderr)
        print(f"calibrating {len(params)} parameters of {machine.name} on {len(recs)} recording(s)", file=sys.stderr)
        t0 = time.monotonic()

        def progress(n, cost, x):
            print(f"\r  simulation {n}: best cost {cost:.4g}", end="", file=sys.stderr, flush=True)
        ex, client = executor_for(a.jobs, a.scheduler)
        try:
            fit = calibrate(data, recs, params, ex, progress, a.max_evaluations, prior=not a.no_prior)
        finally:
            if ex is not None:
                ex.shutdown()
            if client is not None:
                client.close()
        print(file=sys.stderr)
        checked = None
        if checks:
            print(f"checking on {len(checks)} held-out recording(s)", file=sys.stderr)
            checked = check(data, fit, checks)
        out.mkdir(parents=True, exist_ok=True)
        for rec in recs:
            before = simulate(apply(data, params, fit.values0, np.zeros(len(params)), rec), rec)
            after = simulate(apply(data, params, fit.values0, fit.x, rec), rec)
            _plot(out / f"{rec.name}.png", rec, before, after, machine.section_names)
        written = apply(data, params, fit.values0, written_x(fit))
        for rec in checks:
            before = simulate(apply(data, [], {}, np.zeros(0), replace(rec, load_kg=checked.loads_before[rec.name])), rec)
            after = simulate(apply(written, [], {}, np.zeros(0), replace(rec, load_kg=checked.loads_after[rec.name])), rec)
            _plot(out / f"{rec.name}.png", rec, before, after, machine.section_names)
        text = report_text(fit, machine.name, str(path), recs, time.monotonic() - t0, checked)
        (out / "calibration.md").write_text(text)
        print(text)
        pngs = len(recs) + len(checks)
        why = refusal(checked) if checked is not None and written_x(fit).any() else None
        tuned_on = path if why or not written_x(fit).any() else desc_out
        sigmas = {k: Uncertainty(kind, s) for k, (kind, s) in tuning_uncertainty(fit, tuned_on == desc_out).items()}
        (out / "uncertainty.yaml").write_text(uncertainty_yaml(
            sigmas, str(tuned_on.resolve()),
            f"# what {tuned_on.name} is uncertain by after `hydrodamp calibrate` (see calibration.md): tune robustly\n"
            f"# with `tuner offline PLAN --machine {tuned_on} --uncertainty {out / 'uncertainty.yaml'}`\n"))
        if why:
            print(f"hydrodamp calibrate: refused: {why}; {desc_out.name} not written, see {out / 'calibration.md'}",
                  file=sys.stderr)
            if desc_out.exists():
                desc_out.unlink()         # --force: an earlier run's file is not left to be taken for this one's
            return EXIT_REFUSED
        rel = os.path.relpath(path, out.resolve())
        header = (f"# {machine.name} calibrated by `hydrodamp calibrate` from {', '.join(r.name for r in recs)}:\n"
                  f"# only the identified parameters (see calibration.md beside this file)\n")
        desc_out.write_text(calibrated_description(rel, fit, header))
        print(f"wrote {desc_out}, {out / 'calibration.md'}, {out / 'uncertainty.yaml'} and {pngs} PNG(s)")
        return 130 if fit.interrupted else 0
    return cli.run("hydrodamp calibrate", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
