"""What a tuning run leaves behind: the gain-schedule YAML, a CSV per point, PNGs like seed Fig. 30 / 53.

The schedule has the plan's axes (load_kg, angle_deg) for the tuned section, raise and lower tables,
zero gains for the other sections, and a ``tuning`` record the controller ignores: per point its
gains, final cost, open-loop cost, iterations, whether it converged (or why it failed, or that it was
not tuned because the run was interrupted).
"""
from __future__ import annotations

import csv
import itertools
from pathlib import Path

import numpy as np

from hydrodamp_common.config_files import config_dir
from hydrodamp_controller.gain_schedule import (
    AXIS_SCALE,
    DIRECTIONS,
    GAIN_NAMES,
    REST_TABLES,
    GainSchedule,
    GainTable,
)

from .offline import PointResult, gains_tuple
from .plan import TuningPlan


def point_record(r: PointResult) -> dict:
    ep = r.episode
    rec = {"episode": ep.name, "direction": ep.direction, "load_kg": ep.load, "current": ep.current,
           "angle_deg": round(ep.angle_deg, 3),
           "gains": {n: float(v) for n, v in zip(r.gain_names, r.gains)},
           "cost": float(r.cost), "open_loop_cost": float(r.open_loop_cost),
           "reduction_pct": round(r.reduction_pct, 2), "iterations": r.iterations, "converged": r.converged}
    if r.error:
        rec["error"] = r.error
    if r.note:
        rec["note"] = r.note
    if r.stability is not None:
        rec["stability"] = r.stability
        rec["flagged"] = r.flagged
    if r.position is not None:
        p = r.position
        rec["stop_position"] = {"final_diff_deg": round(p.final_diff_deg, 4), "drift_deg": round(p.drift_deg, 4),
                                "drift_open_loop_deg": round(p.drift_open_loop_deg, 4),
                                "from_release_deg": round(p.from_release_deg, 4),
                                "open_loop_from_release_deg": round(p.open_loop_from_release_deg, 4)}
        if p.fails:
            rec["stop_fails"] = p.fails
    return rec


def results_from_schedule(plan: TuningPlan, schedule: GainSchedule) -> list[PointResult]:
    """The tuned points a schedule's ``tuning`` record holds, as results of ``plan``'s episodes (its
    points by name; one the plan no longer has is left out): what ``tuner offline --keep`` keeps."""
    by_name = {e.name: e for e in plan.episodes}
    out = []
    for rec in (schedule.tuning or {}).get("points") or []:
        ep = by_name.get(rec.get("episode"))
        if ep is None or not rec.get("tuned"):
            continue
        names = [b.name for b in plan.gains]
        gains = np.array([float(rec["gains"].get(n, 0.0)) for n in names])
        out.append(PointResult(ep, names, gains, float(rec["cost"]), float(rec["open_loop_cost"]),
                               int(rec.get("iterations", 0)), bool(rec.get("converged", False)),
                               note=rec.get("note", ""), stability=rec.get("stability")))
    return out


def schedule_from_results(plan: TuningPlan, sections: list[str], machine_name: str,
                          results: list[PointResult]) -> GainSchedule:
    """The gain schedule of the plan's grid; a point without a result keeps zero gains (``tuned: false``).

    The moving tables (raise, lower) span every axis of the plan; the tables for the lever at rest
    (rest_after_raise, rest_after_lower), written when the plan tunes them, span all but ``current``."""
    axes = [a for a in ("load_kg", "current", "angle_deg") if a in plan.axes]
    moving = [d for d in plan.directions if d in DIRECTIONS]
    rest = [d for d in plan.directions if d in REST_TABLES]

    def key(direction: str, load: float, current: float, angle: float) -> tuple:
        cur = current if "current" in axes and direction in DIRECTIONS else None
        return (direction, load, cur, angle if "angle_deg" in axes else None)

    episodes = {key(e.direction, e.load, e.current, e.angle_deg): e for e in plan.episodes}
    done = {r.episode.name: r for r in results}
    records = []
    values = {}
    for d in (*DIRECTIONS, *rest):
        t_axes = axes if d in DIRECTIONS else [a for a in axes if a != "current"]
        shape = tuple(len(plan.axes[a]) for a in t_axes)
        values[d] = (t_axes, np.zeros(shape + (3,)))
        # a plan that tunes raise only writes those gains to the lower table too
        src_dir = d if d in plan.directions else moving[0]
        for idx in itertools.product(*(range(n) for n in shape)):
            coord = {a: plan.axes[a][i] for a, i in zip(t_axes, idx)}
            ep = episodes[key(src_dir, coord["load_kg"], coord.get("current"), coord.get("angle_deg"))]
            r = done.get(ep.name)
            if r is None or r.error:
                if d != src_dir:
                    continue
                records.append({"episode": ep.name, "direction": d, "load_kg": ep.load, "current": ep.current,
                                "angle_deg": round(ep.angle_deg, 3), "tuned": False,
                                **({"error": r.error} if r is not None else {})})
                continue
            values[d][1][idx] = gains_tuple(r.gain_names, r.gains)
            if d == src_dir:
                records.append({**point_record(r), "tuned": True})

    def table(d: str) -> GainTable:
        t_axes, vals = values[d]
        return GainTable(tuple(t_axes), [np.array(plan.axes[a]) * AXIS_SCALE[a] for a in t_axes], vals)
    # the tuned section over the plan's grid; the others without axes, zero gains
    tables = {s: ({d: table(d) for d in values} if s == plan.section
                  else {d: GainTable((), [], np.zeros(3)) for d in DIRECTIONS}) for s in sections}
    tuning = {"plan": _short(plan.source), "section": plan.section,
              "cost": {"kind": plan.episodes[0].cost.kind, "targets": sorted(plan.episodes[0].cost.targets())},
              "tuned_gains": [b.name for b in plan.gains], "delay_samples": plan.delay_samples,
              "authority": plan.supervisor.authority,
              # what a live change of the gains may take (the controller refuses values outside)
              "gain_bounds": {b.name: [b.lower, b.upper] for b in plan.gains},
              "points": records}
    return GainSchedule(plan.feedback, plan.hp_cutoff_hz, tables, machine_name, tuning=tuning,
                        angle_hold=plan.angle_hold, lp_cutoff_hz=plan.lp_cutoff_hz, valve_overlap=plan.valve_overlap,
                        lowering_balance=plan.lowering_balance, rest_watch=plan.rest_watch)


def _short(path: str) -> str:
    """A plan in config/ by its name (the record must not depend on where the repository lives)."""
    p = Path(path)
    return p.name if p.parent.resolve() == config_dir().resolve() else str(p)


def write_schedule(path: Path, schedule: GainSchedule, header: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(header + schedule.to_yaml())
    tmp.replace(path)                       # a Ctrl-C mid-write never leaves half a schedule


def write_history(path: Path, r: PointResult) -> None:
    """Iteration history: k, theta(k) per gain, J(k)/J_ol, theta^(k) per gain."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["k", *r.gain_names, "cost_normalised", *(f"{n}_estimate" for n in r.gain_names)])
        w.writerow([0, *([0.0] * len(r.gain_names)), 1.0, *([0.0] * len(r.gain_names))])
        for it in r.history:
            w.writerow([it.k, *(f"{g:.6g}" for g in it.gains), f"{it.cost:.6g}", *(f"{g:.6g}" for g in it.estimate)])


def plot_history(path: Path, r: PointResult) -> None:
    """Seed Fig. 30: the gains and the cost against the iteration."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(r.gain_names)
    fig, axes = plt.subplots(n + 1, 1, figsize=(8, 2.2 * (n + 1)), sharex=True)
    k = np.array([0] + [it.k for it in r.history])
    for i, name in enumerate(r.gain_names):
        g = np.array([0.0] + [it.gains[i] for it in r.history])
        e = np.array([0.0] + [it.estimate[i] for it in r.history])
        axes[i].plot(k, g, lw=0.8, label=f"{name}* run (with dither)")
        axes[i].plot(k, e, lw=1.5, label=f"{name}* estimate")
        axes[i].set_ylabel(f"{name}*")
        axes[i].legend(loc="best", fontsize=8)
        axes[i].grid(alpha=0.3)
    axes[-1].plot(k, [1.0] + [it.cost for it in r.history], color="k", lw=1)
    axes[-1].set_ylabel("J / J open loop")
    axes[-1].set_xlabel("iteration k")
    axes[-1].grid(alpha=0.3)
    ep = r.episode
    fig.suptitle(f"{ep.name}: {ep.direction}, M_L {ep.load:g} kg, {ep.angle_deg:g} deg; "
                 f"J {r.reduction_pct:.0f} % below open loop" + ("" if r.converged else " (not converged)"))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_response(path: Path, r: PointResult, t: np.ndarray, open_loop: dict, tuned: dict, target: str) -> None:
    """Seed Fig. 53: the target output and the raise pressure, open loop against the tuned gains."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [target] + [k for k in ("angle", "p_raise") if k != target]
    fig, axes = plt.subplots(len(keys), 1, figsize=(9, 2.6 * len(keys)), sharex=True)
    units = {"angle": "deg", "accelerometer": "m/s^2", "p_raise": "bar", "p_lower": "bar"}
    for ax, key in zip(axes, keys):
        ax.plot(t, open_loop[key], color="0.5", label="open loop (undamped)")
        ax.plot(t, tuned[key], label="tuned " + ", ".join(f"{n}*={g:.3g}" for n, g in zip(r.gain_names, r.gains)))
        ax.set_ylabel(f"{key}, {units.get(key, '')}")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("time, s")
    fig.suptitle(f"{r.episode.name}: J {r.cost:.4g} vs open loop {r.open_loop_cost:.4g} ({r.reduction_pct:.0f} % lower)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def table(results: list[PointResult]) -> str:
    head = ("| point | dir | M_L kg | angle deg | " + " | ".join(f"{n}*" for n in GAIN_NAMES if any(n in r.gain_names for r in results))
            + " | J open loop | J tuned | reduction % | iterations | converged | final angle diff deg | "
            "drift after the stop deg (open loop) | stop |")
    names = [n for n in GAIN_NAMES if any(n in r.gain_names for r in results)]
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in results:
        ep = r.episode
        if r.error:
            lines.append(f"| {ep.name} | {ep.direction} | {ep.load:g} | {ep.angle_deg:g} | " + " | ".join("-" for _ in names)
                         + f" | failed: {r.error} | | | | | | | |")
            continue
        lines.append(f"| {ep.name} | {ep.direction} | {ep.load:g} | {ep.angle_deg:g} | "
                     + " | ".join(f"{r.gain(n):.4g}" for n in names)
                     + f" | {r.open_loop_cost:.4g} | {r.cost:.4g} | {r.reduction_pct:.1f} | {r.iterations} | "
                     + ("yes" if r.converged else "no") + " | "
                     + (r.position.cells() if r.position is not None else "- | - | -") + " |")
    return "\n".join(lines)
