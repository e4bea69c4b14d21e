"""``tuner``: tune a gain schedule offline or live, or re-evaluate a gain file on a plan's episodes.

    tuner offline PLAN --out DIR [--write SCHEDULE] [--jobs N | --scheduler ADDRESS] [--points REGEX] [--max-iterations N]
                       [--check-between N]
                       [--machine DESC [--uncertainty FILE [--draws N] [--quantile Q]]]
    tuner fleet PLAN --machines DESC [DESC ...] --out DIR [--jobs N | --scheduler ADDRESS]
    tuner evaluate PLAN SCHEDULE [--points REGEX] [--between] [--random N]
    tuner stability SCHEDULE [--out DIR] [--lever X]
    tuner live PLAN --out DIR [--points REGEX] [--iterations N] [--vibration-limit X] ...

PLAN is a tuning plan (``config/tuning_crane.yaml``, a name in config/ or a path). ``offline`` runs
the plant and controller cores in-process, the points in parallel over ``--jobs`` processes, and
writes ``schedule.yaml`` (or ``--write``), ``<point>.csv`` (iteration history), ``<point>.png`` (seed
Fig. 30) and ``<point>_response.png`` (Fig. 53) into DIR; Ctrl-C keeps the finished points (the
schedule is rewritten after each). ``--bag BAG`` replaces every episode's lever input by the operator
commands recorded in a bag. ``--scheduler ADDRESS`` runs the points on a Dask cluster instead of local
processes (every worker needs the suite installed and the config files at the same paths).
``fleet`` tunes one plan for many machine descriptions (variants of a machine, calibrated copies)
at once, every point of every machine on the same executor, and writes DIR/<description>/schedule.yaml
and a table of the fleet. ``live`` tunes over ROS against running nodes (see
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
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path

import numpy as np

from hydrodamp_common.cli import HelpFormatter, add_debug, refuse_existing, run
from hydrodamp_common.config_files import read_yaml_extends, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.stop_request import StopRequest
from hydrodamp_common.topics import SIM_JOINT_STATES
from hydrodamp_controller.gain_schedule import load_schedule

from .between_points import BetweenCheck, check_between
from .episode import profile_from_bag, signals, with_start
from .offline import (
    FINE_SUFFIX,
    GRID_SUFFIX,
    PointResult,
    QueueProgress,
    evaluate_schedule,
    run_episode,
    stability_record,
    tune_point,
)
from .plan import TuningPlan, load_plan, select_episodes
from .plan_tuning import motion_tables, tune_plan
from .results import (
    plot_history,
    plot_response,
    results_from_schedule,
    schedule_from_results,
    table,
    write_history,
    write_schedule,
)
from .robust import draw_descriptions, load_uncertainty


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
        if name.endswith(GRID_SUFFIX):               # a stop point's grid: its searches are done
            base = name.removesuffix(GRID_SUFFIX)
            self.current.pop(base, None)
            self.current.pop(base + FINE_SUFFIX, None)
        self.current[name] = (k, cost)
        self._draw()

    def finished(self, r: PointResult) -> None:
        self.done += 1
        self.current.pop(r.episode.name, None)
        self.current.pop(r.episode.name + FINE_SUFFIX, None)
        self.current.pop(r.episode.name + GRID_SUFFIX, None)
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


def _response_plot(plan: TuningPlan, r: PointResult, out: Path, done: list[PointResult]) -> None:
    """Fig. 53 of a point, a stop behind the moving tables of the points ``done`` (tune_plan)."""
    machine = load_machine(resolve_config(plan.machine))
    ep = r.episode
    k = machine.section_names.index(ep.section)
    ol = run_episode(plan, machine, ep, None)
    cl = run_episode(plan, machine, ep, r.gains, motion_tables(plan, done) if ep.at_rest else None)
    plot_response(out / f"{ep.name}_response.png", r, ol.time, signals(ol, k), signals(cl, k), ep.cost.target)


def offline(args) -> int:
    plan = load_plan(args.plan)
    if args.machine:
        path = resolve_config(args.machine)
        load_machine(path)                   # refused here, before a point runs
        plan = replace(plan, machine=str(path))
    if args.max_iterations:
        plan = replace(plan, max_iterations=args.max_iterations, min_iterations=min(plan.min_iterations, args.max_iterations))
    if args.bag:
        plan = _with_bag(plan, args.bag)
    eps = select_episodes(plan, args.points)
    machine = load_machine(resolve_config(plan.machine))
    out = Path(args.out)
    if args.uncertainty:
        if args.draws < 1:
            raise ConfigError("--draws", args.draws, "must be at least 1")
        if not 0.0 <= args.quantile <= 1.0:
            raise ConfigError("--quantile", args.quantile, "must be in [0, 1]")
        desc = resolve_config(plan.machine)
        sigmas = load_uncertainty(args.uncertainty, read_yaml_extends(desc))
        drawn = draw_descriptions(desc, sigmas, args.draws, out / "draws")
        plan = replace(plan, variants=tuple(str(p) for p in drawn), robust_quantile=args.quantile)
        print(f"robust: every point over {desc.name} and {len(drawn)} descriptions drawn from {args.uncertainty} "
              f"({out / 'draws'})", file=sys.stderr)
    out.mkdir(parents=True, exist_ok=True)
    sched_path = refuse_existing(Path(args.write) if args.write else out / "schedule.yaml", args.force, "write")
    header = (f"# Gain schedule written by hydrodamp_tuner (offline, in-process) from {Path(plan.source).name}.\n"
              f"# Tuned: {', '.join(b.name + '*' for b in plan.gains)} of {plan.section} by extremum seeking from zero gains;\n"
              f"# the 'tuning' record lists every point's cost, open-loop cost, iterations and convergence.\n")
    if plan.variants:
        header += (f"# Robust: every point scored over {resolve_config(plan.machine).name} and {len(plan.variants)} descriptions "
                   f"drawn from {args.uncertainty}, J/J_ol's quantile {plan.robust_quantile:g} the cost.\n")
    bar = ProgressBar(len(eps), plan.max_iterations)
    finished: list[PointResult] = []
    kept: list[PointResult] = []
    incumbents: dict[str, np.ndarray] = {}
    if args.keep:
        # the points not tuned now keep the results a schedule of this plan recorded for them
        selected = {e.name for e in eps}
        old = load_schedule(resolve_config(args.keep), machine.section_names, allow_flagged=True)
        held = results_from_schedule(plan, old)
        kept = [r for r in held if r.episode.name not in selected]
        # the points tuned again: their old gains are a candidate of the new search (tune_point)
        incumbents = {r.episode.name: r.gains for r in held if r.episode.name in selected}
        # a kept verdict is re-made: the schedule must not carry a stale stability check's
        motion = motion_tables(plan, held)
        for r in kept:
            r.stability = stability_record(plan, machine, r.episode, r.gains, motion)
    # Ctrl-C is noted, and raised as KeyboardInterrupt at the next iteration or finished point. In a
    # serial run that is all: raised wherever the main thread happened to be, it was swallowed by a
    # destructor or weakref callback ("Exception ignored in") and the tuner ran on to the end, and
    # once (CI, a fresh clone compiling its numba caches) the run ended on another error, exit 1
    # without "interrupted". In a parallel run the main thread only waits on the workers, so the
    # wait is stopped at once too.
    interrupt = StopRequest()
    parallel = bool(args.scheduler) or (args.jobs > 1 and len(eps) > 1)

    def on_sigint(signum, frame) -> None:
        interrupt.requested = True
        if parallel:
            raise KeyboardInterrupt

    def check_stop() -> None:
        if interrupt.requested:
            raise KeyboardInterrupt

    def progress(*a) -> None:
        check_stop()
        bar.update(*a)

    previous_handler = signal.signal(signal.SIGINT, on_sigint)

    def save() -> None:
        write_schedule(sched_path, schedule_from_results(plan, machine.section_names, machine.name, kept + finished), header)

    def on_result(r: PointResult) -> None:
        finished.append(r)
        save()                       # first: an interrupt during the plots must not lose the point
        check_stop()
        if not r.error:
            write_history(out / f"{r.episode.name}.csv", r)
        bar.finished(r)
        if not r.error:
            plot_history(out / f"{r.episode.name}.png", r)
            _response_plot(plan, r, out, [q for q in kept + finished if not q.episode.at_rest])

    interrupted = False
    results: list[PointResult] | None = None
    t0 = time.monotonic()
    try:
        if args.scheduler:
            with dask_executor(args.scheduler) as ex:
                results = tune_plan(plan, ex, None, on_result, eps, kept, incumbents)
        elif parallel:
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
                    results = tune_plan(plan, ex, QueueProgress(q), on_result, eps, kept, incumbents)
                stop.set()
                th.join()
        else:
            results = tune_plan(plan, None, progress, on_result, eps, kept, incumbents)
    except KeyboardInterrupt:
        interrupted = True
        save()
    finally:
        signal.signal(signal.SIGINT, previous_handler)
    if interrupted:
        print(f"\ninterrupted: {len(finished)} finished point(s) kept in {sched_path}", file=sys.stderr)
    elif results is not None:
        # what tune_plan made of the points once all had run (a stop no better than the open loop
        # zeroed with the motion before it, a motion that spoils its stop zeroed) is what is written:
        # the points as they finished, saved one by one above, are the searches' raw ends
        finished = list(results)
        save()
    order = {e.name: i for i, e in enumerate(eps)}
    finished.sort(key=lambda r: order[r.episode.name])
    print(table(finished))
    print(f"\n{len(finished)}/{len(eps)} points in {time.monotonic() - t0:.0f} s; schedule: {sched_path}", file=sys.stderr)
    ok = not interrupted and len(finished) == len(eps) and not any(r.error for r in finished)
    if ok and args.check_between is not None:
        return 0 if check_written(plan, sched_path, machine.section_names, args.check_between) else 1
    return 0 if ok else 1


def check_written(plan: TuningPlan, path: Path, sections: list[str], n_random: int) -> bool:
    """The written schedule between its points (``between_points``); one that fails there is moved
    aside to ``<name>.refused.yaml`` (nothing lost, nothing a controller would load by its name)."""
    check = check_between(plan, load_schedule(path, sections, allow_flagged=True), n_random)
    print_between(check)
    if not check.failing:
        return True
    refused = path.with_name(f"{path.stem}.refused{path.suffix}")
    path.replace(refused)
    worst = check.worst
    print(f"refused: the schedule is worse than the open loop or moves the boom at {len(check.failing)} of "
          f"{len(check.evaluations)} conditions between its points (worst {worst.episode.name}, "
          f"{check.counted(worst):.1f} %); kept as {refused}", file=sys.stderr)
    return False


class dask_executor:
    """A ``concurrent.futures`` executor on the Dask scheduler at ``address`` (closed with the block)."""

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError("--scheduler", address, "needs dask[distributed] installed") from None
        self.client = Client(address, timeout=30)

    def __enter__(self):
        self.executor = self.client.get_executor()
        return self.executor

    def __exit__(self, *exc) -> None:
        self.executor.shutdown(wait=False)
        self.client.close()


def _fleet_results(ex, eps: dict, plans: dict, results: dict):
    """(description, point result) as each point finishes: the moving points first, then the stop
    points, submitted once every moving point is in ``results``, behind the moving tables those made
    (plan_tuning.tune_plan)."""
    for at_rest in (False, True):
        futures = {}
        for name, es in eps.items():
            motion = motion_tables(plans[name], results[name]) if at_rest else None
            futures.update({ex.submit(tune_point, plans[name], ep, None, motion): name for ep in es if ep.at_rest == at_rest})
        for f in as_completed(futures):
            yield futures[f], f.result()


def fleet(args) -> int:
    """One plan tuned for every description of ``--machines``, all points on one executor."""
    base = load_plan(args.plan)
    if args.max_iterations:
        base = replace(base, max_iterations=args.max_iterations, min_iterations=min(base.min_iterations, args.max_iterations))
    out = Path(args.out)
    plans, machines = {}, {}
    for m in args.machines:
        path = resolve_config(m)
        machine = load_machine(path)          # refused here, before anything runs
        plans[path.stem] = replace(base, machine=str(path))
        machines[path.stem] = machine
        refuse_existing(out / path.stem / "schedule.yaml", args.force, "out")
    if len(plans) != len(args.machines):
        raise ConfigError("--machines", args.machines, "two descriptions share a file name")
    eps = {name: select_episodes(p, args.points) for name, p in plans.items()}
    total = sum(len(e) for e in eps.values())
    results: dict[str, list[PointResult]] = {name: [] for name in plans}
    t0 = time.monotonic()
    local = None if args.scheduler else ProcessPoolExecutor(max_workers=max(1, args.jobs),
                                                            mp_context=multiprocessing.get_context("forkserver"))
    ctx = dask_executor(args.scheduler) if args.scheduler else None
    ex = ctx.__enter__() if ctx else local
    try:
        for i, (name, r) in enumerate(_fleet_results(ex, eps, plans, results), 1):
            results[name].append(r)
            print(f"[{i}/{total}] {name} {r.episode.name}: J {100 * (1 - r.cost / r.open_loop_cost):.0f} % below open loop"
                  if not r.error else f"[{i}/{total}] {name} {r.episode.name}: {r.error}", file=sys.stderr, flush=True)
            if len(results[name]) == len(eps[name]):
                d = out / name
                d.mkdir(parents=True, exist_ok=True)
                order = {e.name: j for j, e in enumerate(eps[name])}
                results[name].sort(key=lambda q: order[q.episode.name])
                write_schedule(d / "schedule.yaml",
                               schedule_from_results(plans[name], machines[name].section_names, machines[name].name, results[name]),
                               f"# Gain schedule written by hydrodamp_tuner (fleet) from {Path(base.source).name} for {name}.\n")
    finally:
        if ctx:
            ctx.__exit__(None, None, None)
        else:
            local.shutdown()
    rows = ["| description | points | mean reduction % | worst point reduction % |", "|---|---|---|---|"]
    for name, rs in results.items():
        red = [100 * (1 - r.cost / r.open_loop_cost) for r in rs if not r.error]
        rows.append(f"| {name} | {len(rs)} | {np.mean(red):.1f} | {min(red):.1f} |" if red else f"| {name} | {len(rs)} | - | - |")
    text = "\n".join(rows)
    (out / "fleet.md").write_text(text + "\n")
    print(text)
    print(f"{total} points of {len(plans)} descriptions in {time.monotonic() - t0:.0f} s: {out}", file=sys.stderr)
    return 0 if all(not r.error for rs in results.values() for r in rs) else 1


def evaluate(args) -> int:
    """Score a gain schedule on the plan's episodes (see ``offline.evaluate_schedule``)."""
    plan = load_plan(args.plan)
    machine = load_machine(resolve_config(plan.machine))
    sched = load_schedule(resolve_config(args.schedule), machine.section_names)
    rows = ["| point | J open loop | J with schedule | reduction % | final angle diff deg | drift after the stop deg "
            "(open loop) | verdict |", "|---|---|---|---|---|---|---|"]
    results = evaluate_schedule(plan, sched, select_episodes(plan, args.points))
    for r in results:
        cells = r.position.cells() if r.position.fails or not math.isnan(r.position.final_diff_deg) else (
            f"{r.final_angle_diff_deg:+.2f} | - | ok")
        rows.append(f"| {r.episode.name} | {r.open_loop_cost:.4g} | {r.cost:.4g} | {r.reduction_pct:.1f} | {cells} |")
    print("\n".join(rows))
    failing = [r for r in results if r.position.fails]
    # a reduction bought with a boom that sinks or ends elsewhere counts as none
    worst = min(0.0 if r.position.fails else r.reduction_pct for r in results)
    print(f"failing_stops: {len(failing)}")
    print(f"worst_point_reduction_pct: {worst:.1f}")
    if args.between or args.random:
        print_between(check_between(plan, sched, args.random, args.seed))
    return 0


def print_between(check: BetweenCheck) -> None:
    """The schedule between its points: a row per condition, the worst, how many fail."""
    rows = ["| condition | J open loop | J with schedule | reduction % | final angle diff deg | verdict |",
            "|---|---|---|---|---|---|"]
    for ev in check.evaluations:
        why = ev.position.fails or ("worse than the open loop" if ev.cost > ev.open_loop_cost else "ok")
        rows.append(f"| {ev.episode.name} | {ev.open_loop_cost:.4g} | {ev.cost:.4g} | {ev.reduction_pct:.1f} | "
                    f"{ev.final_angle_diff_deg:+.2f} | {why} |")
    print("\n" + "\n".join(rows))
    worst = check.worst
    if worst is not None:
        print(f"between_worst: {worst.episode.name}")
        print(f"between_worst_reduction_pct: {check.counted(worst):.1f}")
    print(f"between_failing: {len(check.failing)} of {len(check.evaluations)}")


def stability(args) -> int:
    """Seed 6.3 on what the controller will run: the schedule loaded as the controller loads it (a
    table it would refuse is refused here), every section with gains checked at its grid points,
    between them and beyond them, at the levers where the valve meters and at rest; a root locus
    PNG of each flagged point (or of the least damped one)."""
    from .stability import check_schedule, plot_root_locus, root_locus
    machine = load_machine(resolve_config(args.machine))
    sched = load_schedule(resolve_config(args.schedule), machine.section_names, allow_flagged=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    others = {n: math.radians(a) for n, a in zip(machine.section_names, args.angles_deg)}
    tuned = [s for s, dirs in sched.tables.items() if any(np.any(t.values != 0.0) for t in dirs.values())]
    if not tuned:
        raise ConfigError("schedule", args.schedule, "has no section with a non-zero gain: nothing to check")
    delay = (sched.tuning or {}).get("delay_samples", 1)
    rows = ["| section | table | load kg | angle deg | lever | gains | P* / D* | open loop f Hz / zeta | "
            "closed loop f Hz / zeta | max abs z | flagged |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    flagged, checked = [], []
    for section in tuned:
        def progress(i, n, section=section):
            if i % 10 == 0 or i == n:
                print(f"{section}: {i}/{n} points checked", file=sys.stderr, flush=True)
        pts = check_schedule(machine, sched, section, delay, others, progress)
        for p in pts:
            rows.append(f"| {section} " + p.row())
            checked.append((section, p))
            if p.result.flagged:
                flagged.append((section, p))
    worst = flagged or [min(checked, key=lambda sp: sp[1].result.closed_loop.dominant()[1])]
    for section, p in worst[:6]:
        ang = dict(others)
        ang[section] = math.radians(p.angle_deg)
        locus = root_locus(machine, section, p.load_kg, ang, p.table, p.gains, sched.hp_cutoff_hz, delay, p.lever,
                           lp_cutoff_hz=sched.lp_cutoff_hz, feedback=sched.feedback)
        name = f"{section}_{p.table}_{p.load_kg:g}kg_{p.angle_deg:.0f}deg_{p.lever:.2f}"
        plot_root_locus(out / f"{name}_root_locus.png", locus, f"{section} {p.table} at lever {p.lever:.2f}")
    print("\n".join(rows))
    print(f"checked_points: {len(checked)}")
    print(f"flagged_points: {len(flagged)}")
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
    o.add_argument("--write", default="", help="write the schedule here (default: OUT/schedule.yaml)")
    o.add_argument("--force", action="store_true", help="replace an existing schedule (OUT/schedule.yaml or --write)")
    o.add_argument("--jobs", type=int, default=max(1, multiprocessing.cpu_count()), help="worker processes")
    o.add_argument("--points", default=None, help="regular expression of the point names to tune (default: all)")
    o.add_argument("--max-iterations", type=int, default=0, help="iterations per search (0: the plan's)")
    o.add_argument("--bag", default="", help="replay the operator commands of this bag as every episode's input (default: the plan's profiles)")
    o.add_argument("--scheduler", default="", help="a Dask scheduler's address: run the points there (default: local processes)")
    o.add_argument("--machine", default="", help="tune on this description instead of the plan's (a calibrated one) (default: the plan's)")
    o.add_argument("--uncertainty", default="", metavar="FILE",
                   help="uncertainty.yaml of `hydrodamp calibrate`: tune every point over the description and --draws descriptions drawn from it (the worst J/J_ol, or --quantile, the cost) (default: the description alone)")
    o.add_argument("--draws", type=int, default=4, help="descriptions drawn with --uncertainty")
    o.add_argument("--quantile", type=float, default=1.0, help="the quantile of J/J_ol over the descriptions that is the cost (1: the worst)")
    o.add_argument("--check-between", type=int, default=None, metavar="N",
                   help="once written, score the schedule between its points (and at N random conditions); one worse "
                        "than the open loop there, or whose boom does not stay put, is moved to <name>.refused.yaml "
                        "and the tuner exits 1 (default: no check)")
    o.add_argument("--keep", default="", help="a schedule of this plan: the points --points leaves out keep its results, a point tuned again keeps its gains there if the new search ends worse on the plan's cost (default: they are not tuned)")
    o.set_defaults(func=offline)
    f = command("fleet", "tune one plan for many machine descriptions at once (local processes or a Dask cluster)")
    f.add_argument("plan", help="tuning plan: a name in config/ or a path")
    f.add_argument("--machines", nargs="+", required=True, help="machine descriptions: names in config/ or paths")
    f.add_argument("--out", default="out/fleet", help="directory: <description>/schedule.yaml per machine and fleet.md")
    f.add_argument("--force", action="store_true", help="replace existing schedules")
    f.add_argument("--jobs", type=int, default=max(1, multiprocessing.cpu_count()), help="worker processes (without --scheduler)")
    f.add_argument("--scheduler", default="", help="a Dask scheduler's address (default: local processes)")
    f.add_argument("--points", default=None, help="regular expression of the point names to tune (default: all)")
    f.add_argument("--max-iterations", type=int, default=0, help="iterations per search (0: the plan's)")
    f.set_defaults(func=fleet)
    e = command("evaluate", "score a gain schedule on the plan's episodes")
    e.add_argument("plan", help="tuning plan: a name in config/ or a path")
    e.add_argument("schedule", help="gain schedule: a name in config/ or a path")
    e.add_argument("--points", default=None, help="regular expression of the point names (default: all)")
    e.add_argument("--between", action="store_true",
                   help="also score the schedule between its points: the midpoints of the plan's loads and angles")
    e.add_argument("--random", type=int, default=0, metavar="N",
                   help="and at N random loads and angles within the plan's range, per table and lever")
    e.add_argument("--seed", type=int, default=0, help="of the random conditions")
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
    li.add_argument("--vibration-limit", type=float, default=None,
                    help="abort an episode when its limit signal deviates by more than this from its first sample "
                         "(the signal's unit) and restore the last safe gains (default: 2 x the open-loop episode's)")
    li.add_argument("--timeout-s", type=float, default=30.0, help="how long to wait for the nodes and services, s")
    li.add_argument("--angle-topic", default=SIM_JOINT_STATES.pattern,
                    help="JointState topic of the tuned joint's angle (a machine: /hydrodamp/joint_states)")
    li.add_argument("--sim-time", action="store_true",
                    help="simulator only: the graph runs on the plant's /clock (plant clock:=sim lockstep:=true, the other "
                         "nodes use_sim_time:=true); the lever and the episodes' length go by it")
    li.add_argument("--hold-enable", action="store_true",
                    help="simulator only: the tuner holds the tuning enable itself (on a machine the operator does)")
    li.add_argument("--authority-ramp", type=int, default=5, help="episodes over which authority rises to the plan's")
    li.add_argument("--authority-start", type=float, default=0.3, help="share of the plan's authority at the first episode")
    li.add_argument("--from", dest="from_schedule", default="",
                    help="start each point at this schedule's gains (the offline, calibrated one) (default: zero gains)")
    li.add_argument("--dither", type=float, default=None,
                    help="the plan's dither amplitude times this (default: 0.25 with --from, else 1)")
    li.add_argument("--method", choices=("es", "gp"), default="es",
                    help="es: the seed's extremum seeking (hundreds of episodes); gp: a Gaussian-process model of J searched in a trust region and a safe set (tens; hydrodamp_tuner.safe_bayes)")
    li.add_argument("--prior-machine", default="",
                    help="gp: the description whose in-process J is the model's prior mean (the one the --from schedule was tuned on) (default: none, the start's cost)")
    li.add_argument("--confirm", type=int, default=0,
                    help="re-run the start and the result this often each; write the result only if better beyond the spread")
    li.set_defaults(func=live)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run("tuner", lambda: args.func(args), args.debug)


if __name__ == "__main__":
    raise SystemExit(main())
