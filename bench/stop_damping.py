"""The stop, damped: the shipped schedules against open loop on every stop episode of each machine's plan.

Per machine (the crane and the excavator; the wheel loader's case is the ride, not the stop) and per
stop episode of its tuning plan (``rest_after_raise`` / ``rest_after_lower``: a full-lever motion, the
lever back to zero, at every load and start angle), in-process with the plan's sensor noise and
latency: the tip vibration (Eq. 9.3 on the accelerometer's reading high-passed at 0.5 Hz) over the
2.5 s from the lever's return to zero, open loop and with the shipped schedule; where the boom
settles against the open loop (the angle 2.5 s after the release); how far it creeps in the 10 s
after that; how many valve commands are not exactly zero in those 10 s (a boom at rest gets
none); and how its tip rings in those 10 s against the open loop's (a stop damped over its 2.5 s
must not ring on longer after them). The run is checked to have damped (its supervisor in ``damping`` over the window), so a
fallback cannot pass for a figure.

For the crane's stops, ``--bound`` (on by default) also searches a P*-D* grid of rest gains on the
same episodes, behind the shipped moving tables, with pressure feedback: what the workport sensors
allow at best with the boom ending within 0.1, 0.3 and 1 deg of the open loop's final angle and at
any final angle (the trade the plan's final-angle tolerance chooses). After a raise also after an
undamped motion and with the tip accelerometer's feedback (crane_bound), and the information bound
of the workport readings over that window
(hydrodamp_bringup.estimator_accuracy.linear_bound: how well the best causal linear filter of the
readings follows the tip's motion, against its floor on unrelated targets): the counterbalance
valves shut the chambers in after the stop, and these figures say how much of the ringing the
sensors still see (and, for comparison, would see on the same boom without its counterbalance
valve).

    python bench/stop_damping.py [--machines crane excavator] [--no-bound] [--png out/stop_damping.png]

Prints per episode ``<machine>_<episode>_reduction_pct``, ``..._final_diff_deg``, ``..._creep_deg``,
``..._nonzero_after``, ``..._late_vibration_ratio``; per machine, table (``rest_after_raise`` / ``rest_after_lower``) and load
``stop_reduction_pct_<machine>_<table>_<load>kg`` (the worst of those episodes); per machine and table
its worst load; per machine ``stop_reduction_pct_<machine>``; last ``stop_reduction_pct_min``, the
worst machine and load.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys

import numpy as np
from scipy.signal import butter, sosfiltfilt

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_controller.gain_schedule import constant_schedule, load_schedule
from hydrodamp_tuner.closed_loop import run_closed_loop
from hydrodamp_tuner.costs import integral_abs
from hydrodamp_tuner.extremum_seeking import GainBounds
from hydrodamp_tuner.offline import halving_grid
from hydrodamp_tuner.plan import load_plan

MACHINES = {"crane": ("tuning_crane", "gain_schedule_crane"),
            "excavator": ("tuning_excavator", "gain_schedule_excavator")}
WINDOW_S = 2.5
# the final-angle tolerances of the trade the crane's grid prints (the plan's final_offset
# tolerance is the user's choice; the shipped crane plan's is 0.27 deg, its target 0.3)
FINAL_TOLERANCES_DEG = (0.1, 0.3, 1.0, math.inf)
CREEP_S = 10.0
DT = 0.002


@dataclasses.dataclass
class StopFigures:
    j_open: float
    j_damped: float
    final_diff_deg: float
    creep_deg: float
    nonzero_after: int
    late_ratio: float    # tip vibration in the creep window, damped / open loop: a stop must not ring on longer

    @property
    def reduction_pct(self) -> float:
        return 100.0 * (1.0 - self.j_damped / self.j_open)


def tip_vibration(run, t0: float, span: float = WINDOW_S) -> float:
    """Eq. 9.3 on the first accelerometer's across reading, high-passed at 0.5 Hz, over the stop
    [t0, t0 + span] (2.5 s): the tuner's own cost (costs.integral_abs)."""
    return integral_abs(run.time, run.accelerometers[:, 0, 1], t0, t0 + span, highpass_hz=0.5)


def angle_at(run, k: int, t: float) -> float:
    i = int(np.searchsorted(run.time, t))
    return math.degrees(float(np.mean(run.angles[max(i - 10, 0):i, k])))


def stop_figures(machine, plan, episode, schedule) -> tuple[StopFigures, object, object]:
    """Open loop and damped on one stop episode, extended by the creep window."""
    t_rel = episode.t_release
    prof = dataclasses.replace(episode.profile, duration=t_rel + WINDOW_S + CREEP_S)
    k = machine.section_names.index(episode.section)
    ol = run_closed_loop(machine, prof, None, episode.load, noise=plan.noise, delay_samples=plan.delay_samples)
    cl = run_closed_loop(machine, prof, schedule, episode.load, noise=plan.noise, supervisor=plan.supervisor,
                         delay_samples=plan.delay_samples)
    w = (cl.time >= t_rel) & (cl.time <= t_rel + WINDOW_S)
    if cl.damping[w, k].mean() < 0.99:
        raise SystemExit(f"{episode.name}: the controller was damping in only {100 * cl.damping[w, k].mean():.0f} % "
                         "of the window: this would not measure the damped stop")
    settled = t_rel + WINDOW_S
    after = cl.time > settled
    return StopFigures(tip_vibration(ol, t_rel), tip_vibration(cl, t_rel),
                       angle_at(cl, k, settled) - angle_at(ol, k, settled),
                       angle_at(cl, k, cl.time[-1]) - angle_at(cl, k, settled),
                       int(np.count_nonzero(cl.currents[after, k])),
                       tip_vibration(cl, settled, CREEP_S) / tip_vibration(ol, settled, CREEP_S)), ol, cl


def grid_bound(machine, plan, episode, feedback: str, p_bounds: tuple[float, float], d_bounds: tuple[float, float],
               motion: dict | None = None, n_p: int = 6, n_d: int = 3) -> dict[float, tuple[float, float, float]]:
    """Per final-angle tolerance (``FINAL_TOLERANCES_DEG``, deg from the open loop's end), the best
    (reduction %, P*, D*) of a P*-D* grid of rest gains on one stop episode that leaves the boom
    within it, with ``feedback``; ``motion``: the moving tables that act during the motion before
    the stop (None: that motion undamped). Zero gains are the open loop: 0 % at every tolerance."""
    t_rel = episode.t_release
    k = machine.section_names.index(episode.section)
    ol = run_closed_loop(machine, episode.profile, None, episode.load, noise=plan.noise, delay_samples=plan.delay_samples)
    j0, end0 = tip_vibration(ol, t_rel), angle_at(ol, k, ol.time[-1])
    best = {tol: (0.0, 0.0, 0.0) for tol in FINAL_TOLERANCES_DEG}
    bounds = [GainBounds("P", *p_bounds), GainBounds("D", *d_bounds)]
    for p, d in halving_grid(bounds, {"P": n_p, "D": n_d}):
        sched = constant_schedule(machine.section_names, {episode.section: {"rest_after_raise": (p, 0.0, d),
                                                                            "rest_after_lower": (p, 0.0, d)}},
                                  feedback, plan.hp_cutoff_hz)
        if motion:
            sched.tables[episode.section].update(motion)
        run = run_closed_loop(machine, episode.profile, sched, episode.load, noise=plan.noise, supervisor=plan.supervisor,
                              delay_samples=plan.delay_samples)
        red = 100.0 * (1.0 - tip_vibration(run, t_rel) / j0)
        off = abs(angle_at(run, k, run.time[-1]) - end0)
        for tol in FINAL_TOLERANCES_DEG:
            if off <= tol and red > best[tol][0]:
                best[tol] = (red, float(p), float(d))
    return best


def tolerance_tag(tol: float) -> str:
    return "any_final" if math.isinf(tol) else f"within_{tol:g}deg"


def plot(path: str, runs: list[tuple[str, object, object, float, int]]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 2.6 * len(runs)), squeeze=False)
    sos = butter(2, 0.5, "highpass", fs=1.0 / DT, output="sos")
    for ax, (name, ol, cl, t_rel, k) in zip(axes[:, 0], runs):
        for run, label in ((ol, "open loop"), (cl, "damped")):
            w = (run.time >= t_rel - 0.3) & (run.time <= t_rel + WINDOW_S)
            ax.plot(run.time[w] - t_rel, sosfiltfilt(sos, run.accelerometers[:, 0, 1])[w], lw=0.8, label=label)
        ax.set_title(f"{name}: tip acceleration (high-passed 0.5 Hz) from the lever's return to zero", fontsize=9)
        ax.set_ylabel("m/s^2")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time from the release, s")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--machines", nargs="+", default=list(MACHINES), choices=list(MACHINES))
    ap.add_argument("--no-bound", action="store_true", help="skip the crane's grid and information bound")
    ap.add_argument("--png", default="out/stop_damping.png", help="tip acceleration of each machine's worst stop")
    args = ap.parse_args(argv)
    worst_machine: dict[str, float] = {}
    plots = []
    for name in args.machines:
        plan_name, sched_name = MACHINES[name]
        plan = load_plan(plan_name)
        machine = load_machine(resolve_config(plan.machine))
        schedule = load_schedule(resolve_config(sched_name), machine.section_names)
        stops = [e for e in plan.episodes if e.at_rest]
        if not stops:
            raise SystemExit(f"{plan_name}: the plan has no stop episodes (rest_after_raise / rest_after_lower)")
        by_load: dict[tuple[str, float], list[float]] = {}
        worst = None
        for ep in stops:
            f, ol, cl = stop_figures(machine, plan, ep, schedule)
            by_load.setdefault((ep.direction, ep.load), []).append(f.reduction_pct)
            tag = f"{name}_{ep.name}"
            print(f"{tag}_reduction_pct: {f.reduction_pct:.1f}")
            print(f"{tag}_final_diff_deg: {f.final_diff_deg:+.2f}")
            print(f"{tag}_creep_deg: {f.creep_deg:+.3f}")
            print(f"{tag}_nonzero_after: {f.nonzero_after}")
            print(f"{tag}_late_vibration_ratio: {f.late_ratio:.2f}")
            if worst is None or f.reduction_pct < worst[0]:
                worst = (f.reduction_pct, f"{name} {ep.name}", ol, cl, ep.t_release, machine.section_names.index(ep.section))
            sys.stdout.flush()
        plots.append(worst[1:])
        for (direction, load), reds in sorted(by_load.items()):
            print(f"stop_reduction_pct_{name}_{direction}_{load:g}kg: {min(reds):.1f}")
        for direction in sorted({d for d, _ in by_load}):
            print(f"stop_reduction_pct_{name}_{direction}: {min(min(r) for (d, _), r in by_load.items() if d == direction):.1f}")
        worst_machine[name] = min(min(r) for r in by_load.values())
        print(f"stop_reduction_pct_{name}: {worst_machine[name]:.1f}")
        if name == "crane" and not args.no_bound:
            crane_bound(machine, plan, stops, schedule)
    if args.png:
        from pathlib import Path
        Path(args.png).parent.mkdir(parents=True, exist_ok=True)
        plot(args.png, plots)
        print(f"plot: {args.png}", file=sys.stderr)
    print(f"stop_reduction_pct_min: {min(worst_machine.values()):.1f}")
    return 0


def crane_bound(machine, plan, episodes, schedule) -> None:
    """What the crane's stops allow from the workport sensors, and from the accelerometer.

    Grids of rest gains behind the schedule's moving tables (the motion before the stop damped, as
    the controller runs it), on every stop of the stop set: the trade of ringing against where the
    boom ends, ``grid_best_pressure_fb_<tolerance>_pct`` at final angles within 0.1, 0.3 and 1 deg
    of the open loop's and at any final angle (the motion's lost travel uses up part of a
    tolerance), and its worst stop per tolerance, ``crane_stop_set_grid_best_<tolerance>_pct``. On
    the stops after a raise also: ``..._undamped_motion_pct`` with the motion before the stop
    undamped (what the moving tables cost the stop), ``grid_best_accel_fb_pct`` the same grid on
    the tip accelerometer's feedback; ``workport_bound_corr`` how well the workport readings can
    follow the tip's ringing at all, and ``..._without_counterbalance`` the same on the boom with its
    counterbalance valve taken off."""
    bp, bd = (next(b for b in plan.gains if b.name == n) for n in ("P", "D"))
    motion = {d: schedule.tables[plan.section][d] for d in ("raise", "lower")}
    worst = {tol: math.inf for tol in FINAL_TOLERANCES_DEG}
    for ep in episodes:
        trade = grid_bound(machine, plan, ep, "pressure", (bp.lower, bp.upper), (bd.lower, bd.upper), motion)
        for tol, (red, _, _) in trade.items():
            print(f"crane_{ep.name}_grid_best_pressure_fb_{tolerance_tag(tol)}_pct: {red:.1f}")
            worst[tol] = min(worst[tol], red)
        if ep.direction == "rest_after_raise":
            red_u = grid_bound(machine, plan, ep, "pressure", (bp.lower, bp.upper), (bd.lower, bd.upper))[0.3][0]
            red_a = grid_bound(machine, plan, ep, "acceleration", (-0.2, 0.2), (-0.004, 0.004), motion)[0.3][0]
            print(f"crane_{ep.name}_grid_best_pressure_fb_undamped_motion_pct: {red_u:.1f}")
            print(f"crane_{ep.name}_grid_best_accel_fb_pct: {red_a:.1f}")
            corr, floor = workport_bound(machine, plan, ep)
            print(f"crane_{ep.name}_workport_bound_corr: {corr:.2f}")
            print(f"crane_{ep.name}_workport_bound_floor: {floor:.2f}")
            # the same boom with no counterbalance valve on the section: what the valves hide
            bare = dataclasses.replace(machine, sections=[dataclasses.replace(s, counterbalance=None) if s.name == ep.section
                                                          else s for s in machine.sections])
            print(f"crane_{ep.name}_workport_bound_corr_without_counterbalance: {workport_bound(bare, plan, ep)[0]:.2f}")
        sys.stdout.flush()
    for tol in FINAL_TOLERANCES_DEG:
        print(f"crane_stop_set_grid_best_{tolerance_tag(tol)}_pct: {worst[tol]:.1f}")


def workport_bound(machine, plan, ep) -> tuple[float, float]:
    """(correlation, its floor on unrelated targets) of the best causal linear filter of the open
    loop's workport readings with the tip's band-passed motion over the stop (estimator_accuracy)."""
    from hydrodamp_bringup.estimator_accuracy import linear_bound, surrogate_floor
    run = run_closed_loop(machine, ep.profile, None, ep.load, noise=plan.noise)
    k = machine.section_names.index(ep.section)
    readings = np.column_stack([run.p_wr[:, k], run.p_wl[:, k]]) / 1e5
    sos = butter(2, [0.5, 20.0], "bandpass", fs=1.0 / DT, output="sos")
    target = sosfiltfilt(sos, run.accelerometers[:, 0, 1])
    i0 = int(ep.t_release / DT)
    window = (i0, i0 + int(WINDOW_S / DT))
    return linear_bound(readings, target, *window), surrogate_floor(readings, target, *window)


if __name__ == "__main__":
    raise SystemExit(main())
