"""``tuner``: tune a gain schedule offline or live, or re-evaluate a gain file on a plan's episodes.

    tuner offline PLAN --out DIR [--write SCHEDULE] [--jobs N] [--points REGEX] [--max-iterations N]
    tuner evaluate PLAN SCHEDULE [--points REGEX]
    tuner stability SCHEDULE [--out DIR] [--lever X]
    tuner live PLAN --out DIR [--points REGEX] [--iterations N] [--vibration-limit X] ...

PLAN is a tuning plan (``config/tuning_crane.yaml``, a name in config/ or a path). ``offline`` runs
the plant and controller cores in-process, the points in parallel over ``--jobs`` processes, and
writes ``schedule.yaml`` (or ``--write``), ``<point>.csv`` (iteration history), ``<point>.png`` (seed
Fig. 30) and ``<point>_response.png`` (Fig. 53) into DIR; Ctrl-C keeps the finished points (the
schedule is rewritten after each). ``--bag BAG`` replaces every episode's lever input by the operator
commands recorded in a bag. ``live`` tunes over ROS against running nodes (see
:mod:`hydrodamp_tuner.live`). Exit code 0 when every point was tuned, 1 when one failed or was
interrupted, 2 for bad input (a plan or schedule refused, an existing schedule without --force).
"""
from __future__ import annotations

import argparse
import math
import multiprocessing
import queue
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

from hydrodamp_common.cli import HelpFormatter, add_debug, refuse_existing, run
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_controller.gain_schedule import load_schedule

from .episode import profile_from_bag, signals, with_start
from .offline import (
    FINE_SUFFIX,
    PointResult,
    QueueProgress,
    evaluate_schedule,
    run_episode,
    tune_plan,
)
from .plan import TuningPlan, load_plan, select_episodes
from .results import (
    plot_history,
    plot_response,
    schedule_from_results,
    table,
    write_history,
    write_schedule,
)


class ProgressBar:
    """One status line per point (points done, iteration, current J/J_ol), redrawn in place on a
    terminal and every few seconds otherwise (a log)."""

    def __init__(self, total_points: int, max_iterations: int, out=sys.stderr):
        self.total, self.max_it, self.out = total_points, max_iterations, out
        self.done = 0
        self.current: dict[str, tuple[int, float]] = {}
        self.t0 = time.monotonic()
        self._last = 0.0
        self.tty = hasattr(out, "isatty") and out.isatty()

    def update(self, name: str, k: int, n: int, cost: float) -> None:
        if name.endswith(FINE_SUFFIX):               # a point's second search: its first one is done
            self.current.pop(name.removesuffix(FINE_SUFFIX), None)
        self.current[name] = (k, cost)
        self._draw()

    def finished(self, r: PointResult) -> None:
        self.done += 1
        self.current.pop(r.episode.name, None)
        self.current.pop(r.episode.name + FINE_SUFFIX, None)
        status = f"failed: {r.error}" if r.error else (f"J {r.reduction_pct:.0f} % below open loop, "
                                                       f"{r.iterations} iterations" + ("" if r.converged else ", not converged"))
        self._line(f"point {self.done}/{self.total} {r.episode.name}: {status}", final=True)

    def _draw(self) -> None:
        now = time.monotonic()
        if now - self._last < (0.2 if self.tty else 5.0):
            return
        self._last = now
        parts = [f"{n} it {k}/{self.max_it} J/J_ol {c:.3f}" for n, (k, c) in sorted(self.current.items())]
        bar_n = int(20 * self.done / max(1, self.total))
        self._line(f"[{'#' * bar_n}{'.' * (20 - bar_n)}] {self.done}/{self.total} points, "
                   f"{now - self.t0:.0f} s | " + " | ".join(parts))

    def _line(self, text: str, final: bool = False) -> None:
        if self.tty:
            self.out.write("\r\033[K" + text + ("\n" if final else ""))
        else:
            self.out.write(text + "\n")
        self.out.flush()


def _with_bag(plan: TuningPlan, bag: str) -> TuningPlan:
    machine = load_machine(resolve_config(plan.machine))
    prof = profile_from_bag(bag, machine.section_names, [s.joint.angle_name for s in machine.sections])
    eps = []
    for e in plan.episodes:
        p = replace(prof, initial_angles={**e.profile.initial_angles, **prof.initial_angles})
        eps.append(replace(e, profile=with_start(p, e.section, e.angle_deg, e.load)))
    return replace(plan, episodes=eps)


def _response_plot(plan: TuningPlan, r: PointResult, out: Path) -> None:
    machine = load_machine(resolve_config(plan.machine))
    ep = r.episode
    k = machine.section_names.index(ep.section)
    ol = run_episode(plan, machine, ep, None)
    cl = run_episode(plan, machine, ep, r.gains)
    plot_response(out / f"{ep.name}_response.png", r, ol.time, signals(ol, k), signals(cl, k), ep.cost.target)


def offline(args) -> int:
    plan = load_plan(args.plan)
    if args.max_iterations:
        plan = replace(plan, max_iterations=args.max_iterations, min_iterations=min(plan.min_iterations, args.max_iterations))
    if args.bag:
        plan = _with_bag(plan, args.bag)
    eps = select_episodes(plan, args.points)
    machine = load_machine(resolve_config(plan.machine))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sched_path = refuse_existing(Path(args.write) if args.write else out / "schedule.yaml", args.force, "write")
    header = (f"# Gain schedule written by hydrodamp_tuner (offline, in-process) from {Path(plan.source).name}.\n"
              f"# Tuned: {', '.join(b.name + '*' for b in plan.gains)} of {plan.section} by extremum seeking from zero gains;\n"
              f"# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.\n")
    bar = ProgressBar(len(eps), plan.max_iterations)
    finished: list[PointResult] = []
    # Python raises Ctrl-C's KeyboardInterrupt wherever the main thread is, and a destructor or a
    # weakref callback (a garbage collection after the plots) swallows it ("Exception ignored in"):
    # a fresh clone's tuner ran on to the end that way. The request is kept, and raised again at the
    # next iteration or finished point, where nothing can swallow it.
    stop_requested = threading.Event()

    def on_sigint(signum, frame) -> None:
        stop_requested.set()
        raise KeyboardInterrupt

    def check_stop() -> None:
        if stop_requested.is_set():
            raise KeyboardInterrupt

    def progress(*a) -> None:
        check_stop()
        bar.update(*a)

    previous_handler = signal.signal(signal.SIGINT, on_sigint)

    def save() -> None:
        write_schedule(sched_path, schedule_from_results(plan, machine.section_names, machine.name, finished), header)

    def on_result(r: PointResult) -> None:
        finished.append(r)
        save()                       # first: an interrupt during the plots must not lose the point
        check_stop()
        if not r.error:
            write_history(out / f"{r.episode.name}.csv", r)
        bar.finished(r)
        if not r.error:
            plot_history(out / f"{r.episode.name}.png", r)
            _response_plot(plan, r, out)

    interrupted = False
    t0 = time.monotonic()
    try:
        if args.jobs > 1 and len(eps) > 1:
            with multiprocessing.Manager() as mgr:
                q = mgr.Queue()
                stop = threading.Event()

                def pump() -> None:
                    while not stop.is_set():
                        try:
                            bar.update(*q.get(timeout=0.2))
                        except (queue.Empty, EOFError, OSError):
                            pass   # nothing new, or the manager going away at the end
                th = threading.Thread(target=pump, daemon=True)
                th.start()
                ctx = multiprocessing.get_context("forkserver")
                with ProcessPoolExecutor(max_workers=args.jobs, mp_context=ctx) as ex:
                    tune_plan(plan, ex, QueueProgress(q), on_result, eps)
                stop.set()
                th.join()
        else:
            tune_plan(plan, None, progress, on_result, eps)
    except KeyboardInterrupt:
        interrupted = True
        save()
    finally:
        signal.signal(signal.SIGINT, previous_handler)
    if interrupted:
        print(f"\ninterrupted: {len(finished)} finished point(s) kept in {sched_path}", file=sys.stderr)
    order = {e.name: i for i, e in enumerate(eps)}
    finished.sort(key=lambda r: order[r.episode.name])
    print(table(finished))
    print(f"\n{len(finished)}/{len(eps)} points in {time.monotonic() - t0:.0f} s; schedule: {sched_path}", file=sys.stderr)
    ok = not interrupted and len(finished) == len(eps) and not any(r.error for r in finished)
    return 0 if ok else 1


def evaluate(args) -> int:
    """Score a gain schedule on the plan's episodes (see ``offline.evaluate_schedule``)."""
    plan = load_plan(args.plan)
    machine = load_machine(resolve_config(plan.machine))
    sched = load_schedule(resolve_config(args.schedule), machine.section_names)
    rows = ["| point | J open loop | J with schedule | reduction % | final angle diff deg |", "|---|---|---|---|---|"]
    results = evaluate_schedule(plan, sched, select_episodes(plan, args.points))
    for r in results:
        rows.append(f"| {r.episode.name} | {r.open_loop_cost:.4g} | {r.cost:.4g} | {r.reduction_pct:.1f} | "
                    f"{r.final_angle_diff_deg:+.2f} |")
    print("\n".join(rows))
    print(f"worst_point_reduction_pct: {min(r.reduction_pct for r in results):.1f}")
    return 0


def stability(args) -> int:
    """Seed 6.3 for every point of a tuned schedule: modes open against closed loop, root loci."""
    from hydrodamp_common.config_files import read_yaml

    from .stability import check_point, plot_root_locus, root_locus
    path = resolve_config(args.schedule)
    d = read_yaml(path)
    tuning = d.get("tuning") if isinstance(d, dict) else None
    if not tuning or not tuning.get("points"):
        raise ConfigError("tuning", None, f"{path} has no tuner record to check (points, their loads and angles)")
    machine = load_machine(resolve_config(args.machine))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    section = tuning["section"]
    k = machine.section_names.index(section)
    rows = ["| point | lever | open loop f Hz / zeta | closed loop f Hz / zeta | max abs z | stable | flagged |",
            "|---|---|---|---|---|---|---|"]
    flagged = 0
    for p in tuning["points"]:
        if not p.get("tuned", True):
            continue
        ang = {n: math.radians(a) for n, a in zip(machine.section_names, args.angles_deg)}
        ang[machine.section_names[k]] = math.radians(p["angle_deg"])
        g = (p["gains"].get("P", 0.0), p["gains"].get("I", 0.0), p["gains"].get("D", 0.0))
        lever = p.get("current", 1.0) if args.lever is None else args.lever
        r = check_point(machine, section, p["load_kg"], ang, p["direction"], g, d.get("hp_cutoff_hz", 1.0),
                        d.get("feedback", "pressure"), tuning.get("delay_samples", 0), lever,
                        lp_cutoff_hz=d.get("lp_cutoff_hz"))
        rec = r.record()
        flagged += rec["flagged"]
        rows.append(f"| {p['episode']} | {rec['lever']:+.2f} | {rec['open_loop']['f_hz']:.2f} / {rec['open_loop']['zeta']:.3f} | "
                    f"{rec['closed_loop']['f_hz']:.2f} / {rec['closed_loop']['zeta']:.3f} | {rec['max_abs_z']:.5f} | "
                    f"{'yes' if rec['stable'] else 'NO'} | {'FLAGGED' if rec['flagged'] else 'no'} |")
        locus = root_locus(machine, section, p["load_kg"], ang, p["direction"], g, d.get("hp_cutoff_hz", 1.0),
                           tuning.get("delay_samples", 0), lever, lp_cutoff_hz=d.get("lp_cutoff_hz"))
        plot_root_locus(out / f"{p['episode']}_root_locus.png", locus, f"{p['episode']} at lever {lever:+.2f}")
    print("\n".join(rows))
    print(f"flagged_points: {flagged}")
    return 1 if flagged else 0


def live(args) -> int:
    from .live import main as live_main  # rclpy only for this sub-command
    return live_main(args)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tuner", description=__doc__, formatter_class=HelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)

    def command(name: str, text: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=text, description=text, formatter_class=HelpFormatter)
        add_debug(p)
        return p
    o = command("offline", "tune in-process on the simulator cores")
    o.add_argument("plan", help="tuning plan: a name in config/ or a path")
    o.add_argument("--out", default="out/tuning", help="directory of the histories, plots and schedule.yaml")
    o.add_argument("--write", default="", help="write the schedule here instead of OUT/schedule.yaml")
    o.add_argument("--force", action="store_true", help="replace an existing schedule (OUT/schedule.yaml or --write)")
    o.add_argument("--jobs", type=int, default=max(1, multiprocessing.cpu_count()), help="worker processes")
    o.add_argument("--points", default=None, help="regular expression of the point names to tune (default: all)")
    o.add_argument("--max-iterations", type=int, default=0, help="iterations per search (0: the plan's)")
    o.add_argument("--bag", default="", help="replay the operator commands of this bag as every episode's input")
    o.set_defaults(func=offline)
    e = command("evaluate", "score a gain schedule on the plan's episodes")
    e.add_argument("plan", help="tuning plan: a name in config/ or a path")
    e.add_argument("schedule", help="gain schedule: a name in config/ or a path")
    e.add_argument("--points", default=None, help="regular expression of the point names (default: all)")
    e.set_defaults(func=evaluate)
    st = command("stability", "poles open against closed loop at every point of a tuned schedule")
    st.add_argument("schedule", help="gain schedule: a name in config/ or a path")
    st.add_argument("--machine", default="crane", help="machine description: a name in config/ or a path")
    st.add_argument("--out", default="out/stability", help="directory of the root-locus PNGs")
    st.add_argument("--lever", type=float, default=None, help="linearise at this lever instead of each point's")
    st.add_argument("--angles-deg", type=float, nargs="+", default=[45.0, 90.0],
                    help="the other sections' angles (the tuned one comes from the point)")
    st.set_defaults(func=stability)
    li = command("live", "tune over ROS against running nodes (simulator or machine)")
    li.add_argument("plan", help="tuning plan: a name in config/ or a path")
    li.add_argument("--out", default="out/tuning_live", help="directory of the histories, plots and schedule.yaml")
    li.add_argument("--force", action="store_true", help="replace an existing OUT/schedule.yaml")
    li.add_argument("--points", default=None, help="regular expression of the point names to tune (default: all)")
    li.add_argument("--iterations", type=int, default=0, help="iterations per point (0: the plan's)")
    li.add_argument("--controller", default="/hydrodamp_controller", help="the controller node's name")
    li.add_argument("--reset", choices=("sim", "operator"), default="sim",
                    help="sim: call /hydrodamp/sim/reset before each episode; operator: wait for Enter")
    li.add_argument("--vibration-limit", type=float, default=math.inf,
                    help="abort an episode when |target| exceeds this (target's unit) and restore the last safe gains")
    li.add_argument("--timeout-s", type=float, default=30.0, help="how long to wait for the nodes and services, s")
    li.set_defaults(func=live)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run("tuner", lambda: args.func(args), args.debug)


if __name__ == "__main__":
    raise SystemExit(main())
