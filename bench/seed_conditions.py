"""The seed's own test conditions on the crane, with the shipped schedule, scored as the seed scores them.

Seed 7.4's test conditions - 1: the outer-boom raise step from psi_min (``seed_7_3_raise_step``), 2: the
sudden stop after a raise at full lever from 105 deg (``seed_7_4_stop_after_raise``), 3: the raise step
with the telescopic boom extended (``seed_7_4_raise_telescope_extended``, on ``crane_telescope_extended``)
- then every stop of the crane's stop set (its tuning plan's ``rest_after_raise`` / ``rest_after_lower``
episodes) and the stops between the schedule's points (``bench/rest_hold.py``'s crane stops: 0 / 250
/ 750 kg, 100 / 115 deg, raising and lowering). In-process, with the crane plan's sensor noise, latency
and supervisor, open loop and with ``config/gain_schedule_crane.yaml``. Each run is cut into its
motion and its stop and scored by ``hydrodamp report``'s own figures (:func:`report.segment_figures`,
the ones ``make demo`` tabulates from its bags): J_psi (Eq. 6.41), the angle's overshoot beyond the
final angle and settling time into 0.2 deg over the 2.5 s after the release, the tip vibration
(Eq. 9.3) - and the final angle against the open loop's. The seed's "about 30 % reduction of the
settling time and overshoot" is read off Fig. 55, which plots the outer boom end's tangential and
centripetal accelerations and the raise workport's pressure, not the angle: those three signals'
overshoot (the largest deviation from the final value over the segment) and settling time (until
they stay within 10 % of the open loop's overshoot) are printed too, as ``fig55``. A reduction is
``100 (1 - damped / open loop)``; a stop whose boom does not stay put (``performance.stop_fails``)
counts 0.

    python bench/seed_conditions.py [--png out/seed_conditions.png]

Prints per condition ``<condition>_{J,tip,overshoot,settling}_reduction_pct`` (the angle's),
``<condition>_final_diff_deg`` and ``<condition>_fig55_<a_T|a_c|p_WR>_{overshoot,settling}_reduction_pct``;
per stop of the stop set and between the points its tip reduction; ``stop_set_min_pct``,
``between_points_min_pct``; last ``seed_conditions_min_pct``: the smallest of condition 2's Fig. 55
overshoot and settling reductions, the stop set's and the between-points stops' tip reductions and
conditions 1 and 3's J reductions (the seed: about 30 % each, issue goal >= 30).
"""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rest_hold import stop_in_process, stops

from hydrodamp_bringup.report import run_signals, segment_figures, segments
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_controller.gain_schedule import load_schedule
from hydrodamp_controller.performance import stop_fails
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.plan import load_plan

PLAN, SCHEDULE = "tuning_crane", "gain_schedule_crane"


@dataclass(frozen=True)
class Condition:
    name: str
    profile: str            # config/cycles.yaml
    machine: str            # description in config/
    segment: str            # the segment the seed scores: 'motion' (the raise) or 'stop'


CONDITIONS = (Condition("condition_1_raise_step", "seed_7_3_raise_step", "crane", "motion"),
              Condition("condition_2_stop_after_raise", "seed_7_4_stop_after_raise", "crane", "stop"),
              Condition("condition_3_raise_telescope_extended", "seed_7_4_raise_telescope_extended",
                        "crane_telescope_extended", "motion"))
# what Fig. 55 compares: the outer boom end's tangential and centripetal accelerations (the tip
# accelerometer across and along the boom) and the raise workport's pressure (bar)
FIG55_SIGNALS = {"a_T": lambda r, k: r.accelerometers[:, 0, 1], "a_c": lambda r, k: r.accelerometers[:, 0, 0],
                 "p_WR": lambda r, k: r.p_wr[:, k] / 1e5}
BAND_SHARE = 0.1        # settled: within 10 % of the open loop's overshoot
FIGURES = (("J", "J_psi"), ("tip", "accel_vibration_m_s"), ("overshoot", "overshoot_deg"), ("settling", "settling_s"))


def scored(machine, profile, section: str, load: float, schedule, plan, kind: str) -> tuple[dict, dict]:
    """(open loop, damped) figures of the run's first segment of ``kind``."""
    out = []
    for s in (None, schedule):
        run = run_closed_loop(machine, profile, s, load, noise=plan.noise, supervisor=plan.supervisor,
                              delay_samples=plan.delay_samples)
        sig = run_signals(run, machine.section_names, profile, section, "open_loop" if s is None else "damping")
        seg = next(g for g in segments(sig) if g.kind == kind)
        out.append(segment_figures(sig, seg) | {"run": run, "segment": seg})
    return out[0], out[1]


def transient(t: np.ndarray, v: np.ndarray, t0: float, t1: float, band: float | None = None) -> tuple[float, float, float]:
    """Overshoot and settling time of a vibration signal over [t0, t1], as Fig. 55 reads them: the
    largest deviation from the signal's final value (its mean over the last 0.3 s), and the time
    from t0 until it stays within ``band`` of it (``BAND_SHARE`` of the overshoot if None). (overshoot,
    settling s, band)."""
    w = (t >= t0) & (t <= t1)
    tt, vv = t[w], v[w]
    dev = np.abs(vv - np.mean(vv[tt >= tt[-1] - 0.3]))
    overshoot = float(dev.max())
    band = BAND_SHARE * overshoot if band is None else band
    out = np.nonzero(dev > band)[0]
    return overshoot, (float(tt[out[-1]] - t0) if len(out) else 0.0), band


def fig55(ol: dict, dm: dict, k: int) -> dict[str, tuple[float, float]]:
    """Per Fig. 55 signal (overshoot, settling) reductions of the damped run, the settling band taken
    from the open loop's overshoot for both."""
    seg = ol["segment"]
    out = {}
    for name, get in FIG55_SIGNALS.items():
        o_ol, s_ol, band = transient(ol["run"].time, get(ol["run"], k), seg.t0, seg.t1)
        o_dm, s_dm, _ = transient(dm["run"].time, get(dm["run"], k), seg.t0, seg.t1, band)
        out[name] = (reduction(o_ol, o_dm), reduction(s_ol, s_dm))
    return out


def reduction(ol: float, dm: float) -> float:
    return 100.0 * (1.0 - dm / ol) if ol > 0 else math.nan


def stop_counted(ol: dict, dm: dict) -> tuple[float, str]:
    """The stop's tip reduction, 0 if its boom does not stay put (and why)."""
    why = stop_fails(dm["drift_deg"], ol["drift_deg"], dm["final_deg"] - ol["final_deg"],
                     dm["from_release_deg"], ol["from_release_deg"])
    return (0.0 if why else reduction(ol["accel_vibration_m_s"], dm["accel_vibration_m_s"])), why


def plot(path: str, runs: list[tuple[str, dict, dict, int]]) -> None:
    """Per condition the outer boom's angle and the tip's acceleration across the boom, open loop and
    damped; the scored segment shaded."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(runs), 2, figsize=(11, 2.6 * len(runs)), squeeze=False)
    for row, (title, ol, dm, k) in zip(axes, runs):
        for f, colour, label in ((ol, "0.5", "open loop"), (dm, "C0", "damped")):
            r = f["run"]
            row[0].plot(r.time, np.degrees(r.angles[:, k]), color=colour, label=label)
            row[1].plot(r.time, r.accelerometers[:, 0, 1], color=colour, lw=0.8, label=label)
        seg = ol["segment"]
        for ax in row:
            ax.axvspan(seg.t0, seg.t1, color="C1", alpha=0.12)
        row[0].set_title(f"{title}: angle", fontsize=9)
        row[1].set_title(f"{title}: tip acceleration ({seg.kind} shaded)", fontsize=9)
        row[0].set_ylabel("psi deg")
        row[1].set_ylabel("m/s^2")
        row[0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t s")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--png", default="out/seed_conditions.png", help="the outer boom's angle per test condition")
    args = ap.parse_args(argv)
    plan = load_plan(PLAN)
    profiles = load_profiles(resolve_config("cycles"))
    limits = []
    plots = []
    for c in CONDITIONS:
        machine = load_machine(resolve_config(c.machine))
        schedule = load_schedule(resolve_config(SCHEDULE), machine.section_names)
        prof = profiles[c.profile]
        ol, dm = scored(machine, prof, plan.section, prof.load or 0.0, schedule, plan, c.segment)
        reds = {key: reduction(ol[f], dm[f]) for key, f in FIGURES}
        for key, f in FIGURES:
            if not math.isnan(ol[f]):           # overshoot and settling: a stop's figures only
                print(f"{c.name}_{key}_reduction_pct: {reds[key]:.1f}")
        print(f"{c.name}_final_diff_deg: {dm['final_deg'] - ol['final_deg']:+.2f}")
        k = machine.section_names.index(plan.section)
        seed = fig55(ol, dm, k)
        for sig, (o, st) in seed.items():
            print(f"{c.name}_fig55_{sig}_overshoot_reduction_pct: {o:.1f}")
            print(f"{c.name}_fig55_{sig}_settling_reduction_pct: {st:.1f}")
        print(f"[{c.name}] open loop: " + ", ".join(f"{f} {ol[f]:.3g}" for _, f in FIGURES)
              + "; damped: " + ", ".join(f"{f} {dm[f]:.3g}" for _, f in FIGURES), file=sys.stderr)
        if c.segment == "stop":         # the seed's figure: overshoot and settling of Fig. 55's signals
            worst = min(min(v) for v in seed.values())
            print(f"{c.name}_fig55_min_pct: {worst:.1f}")
            limits.append(worst)
        else:
            limits.append(reds["J"])
        plots.append((c.name, ol, dm, machine.section_names.index(plan.section)))
    machine = load_machine(resolve_config(plan.machine))
    schedule = load_schedule(resolve_config(SCHEDULE), machine.section_names)
    stop_set = []
    for ep in (e for e in plan.episodes if e.at_rest):
        ol, dm = scored(machine, ep.profile, ep.section, ep.load, schedule, plan, "stop")
        red, why = stop_counted(ol, dm)
        stop_set.append(red)
        print(f"stop_set_{ep.name}_tip_reduction_pct: {red:.1f}")
        print(f"[stop set] {ep.name}: {red:.1f} %{' FAILS: ' + why if why else ''}", file=sys.stderr)
    print(f"stop_set_min_pct: {min(stop_set):.1f}")
    between = []
    for direction, load, angle in stops((0, 250, 750), (100, 115)):
        red, _, _, _, why = stop_in_process(machine, schedule, None, plan.section, direction, load, angle, 1.0,
                                            plan.supervisor)
        red = 0.0 if why else red
        between.append(red)
        print(f"between_{'raise' if direction > 0 else 'lower'}_{load:g}kg_{angle:g}deg_tip_reduction_pct: {red:.1f}")
    print(f"between_points_min_pct: {min(between):.1f}")
    if args.png:
        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        plot(args.png, plots)
        print(f"plot: {args.png}", file=sys.stderr)
    print(f"seed_conditions_min_pct: {min(limits + stop_set + between):.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
