"""A whole plan tuned in-process: the moving points, then the stops behind the moving tables they made.

:func:`tune_plan` maps :func:`offline.tune_point` over any ``concurrent.futures.Executor`` (a
``ProcessPoolExecutor`` on this machine, a cluster's executor, for example Dask's
``Client.get_executor()``). Its own module: it needs the schedule the finished points make
(results.schedule_from_results), and results needs offline's point results.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable
from concurrent.futures import Executor, Future, as_completed

import numpy as np

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_controller.gain_schedule import GainTable

from . import offline
from .episode import Episode
from .offline import PointResult, Progress
from .plan import TuningPlan
from .results import schedule_from_results


def motion_tables(plan: TuningPlan, results: list[PointResult]) -> dict[str, GainTable] | None:
    """The moving tables (raise, lower) of the plan's section that ``results`` make, for its stop
    points to run during the motion before the stop; None if no moving point is among them."""
    if not any(not r.episode.at_rest and not r.error for r in results):
        return None
    sections = load_machine(resolve_config(plan.machine)).section_names
    schedule = schedule_from_results(plan, sections, "", results)
    return {d: schedule.tables[plan.section][d] for d in ("raise", "lower")}


def _tune_points(plan: TuningPlan, executor: Executor | None, progress: Progress | None,
                 on_result: Callable[[PointResult], None] | None, eps: list[Episode],
                 motion: dict[str, GainTable] | None, incumbents: dict[str, np.ndarray]) -> list[PointResult]:
    if executor is None:
        out = []
        for ep in eps:
            r = offline.tune_point(plan, ep, progress, motion, incumbents.get(ep.name))
            if on_result:
                on_result(r)
            out.append(r)
        return out
    futures: list[Future] = [executor.submit(offline.tune_point, plan, ep, progress, motion, incumbents.get(ep.name))
                              for ep in eps]
    try:
        for f in as_completed(futures):
            if on_result:
                on_result(f.result())
    except BaseException:            # Ctrl-C: the finished points were handed out, drop the rest
        for f in futures:
            f.cancel()
        raise
    return [f.result() for f in futures]


def no_stop_worse_than_open_loop(results: list[PointResult]) -> list[PointResult]:
    """A stop point whose best gains still score no better than the open loop (its cost, with the
    plan's final-offset and creep terms, against the undamped machine's) gets zero gains, and so does
    the moving point at its load and angle, whose table acts during the motion before the stop: the
    stop is then the open loop's. Both are reported as such in their notes."""
    out = list(results)
    for i, r in enumerate(out):
        if not r.episode.at_rest or r.error or not r.cost >= r.open_loop_cost:
            continue
        moving = r.episode.direction.removeprefix("rest_after_")
        why = (f"no better than the open loop after tuning (J/J_ol {r.cost / r.open_loop_cost:.3f}): zero gains "
               f"here and at the {moving} table's point of the same load and angle")
        out[i] = dataclasses.replace(r, gains=np.zeros_like(r.gains), cost=r.open_loop_cost, converged=False,
                                     stability=None, position=None, note="; ".join(n for n in (r.note, why) if n))
        for j, m in enumerate(out):
            e = m.episode
            if (not e.at_rest and e.direction == moving and e.load == r.episode.load
                    and e.angle_deg == r.episode.angle_deg and np.any(m.gains)):
                out[j] = dataclasses.replace(m, gains=np.zeros_like(m.gains), cost=m.open_loop_cost, stability=None, position=None,
                                             note="; ".join(n for n in (m.note, f"zero gains: the stop after it "
                                                                        f"({r.episode.name}) was {why}") if n))
    return out


MOTION_SPOILS = 1.05      # a stop behind its damped motion may cost this much more than behind the open loop's


def no_motion_spoils_its_stop(plan: TuningPlan, results: list[PointResult], kept: list[PointResult]) -> list[PointResult]:
    """The moving tables with the stop that follows in view: each stop point's gains are scored once
    more behind an undamped motion; where the damped motion makes the stop cost more than
    MOTION_SPOILS times that (ring more, end elsewhere, creep: the stop's cost has all three), the
    moving point of its load and angle gets zero gains, reported in both notes. A motion's gains may
    not buy its own vibration with the stop's."""
    motion = motion_tables(plan, [*kept, *results])
    if motion is None:
        return results
    machine = load_machine(resolve_config(plan.machine))
    out = list(results)
    for i, r in enumerate(out):
        if not r.episode.at_rest or r.error or not np.any(r.gains):
            continue
        behind_open_loop = offline.EpisodeScorer(plan, machine, r.episode, None)(r.gains)
        if not r.cost > MOTION_SPOILS * behind_open_loop:
            continue
        moving = r.episode.direction.removeprefix("rest_after_")
        why = (f"behind the damped {moving} the stop costs {r.cost / behind_open_loop:.2f} x what it costs behind "
               f"the undamped one")
        for j, m in enumerate(out):
            e = m.episode
            if (not e.at_rest and e.direction == moving and e.load == r.episode.load
                    and e.angle_deg == r.episode.angle_deg and np.any(m.gains)):
                out[j] = dataclasses.replace(m, gains=np.zeros_like(m.gains), cost=m.open_loop_cost, stability=None,
                                             note="; ".join(n for n in (m.note, f"zero gains: {why} ({r.episode.name})") if n))
                out[i] = dataclasses.replace(out[i], cost=behind_open_loop, position=None,
                                             note="; ".join(n for n in (out[i].note, f"{why}: the motion's gains zeroed") if n))
    return out


def tune_plan(plan: TuningPlan, executor: Executor | None = None, progress: Progress | None = None,
              on_result: Callable[[PointResult], None] | None = None,
              episodes: list[Episode] | None = None, kept: list[PointResult] | None = None,
              incumbents: dict[str, np.ndarray] | None = None) -> list[PointResult]:
    """Tune every point of the plan (or ``episodes``); results in the plan's order.

    The moving points run first; the stop points then run with the moving tables those results and
    ``kept`` (the points a ``--keep`` schedule holds) make damping the motion before the stop, as
    the controller will: rest gains tuned after an undamped motion met, behind the moving tables,
    another boom state at the release and left it up to 1.4 deg off the open loop's final angle
    (bench/stop_damping.py). With an executor, points run in parallel; ``progress`` must then be
    picklable (a :class:`QueueProgress` on a ``multiprocessing.Manager`` queue is), or None.
    ``on_result`` is called in this process as each point finishes, so a caller can save finished
    points before an interrupt. ``incumbents``: by point name, the gains a schedule already holds
    for points tuned again (see :func:`offline.tune_point`)."""
    eps = episodes if episodes is not None else plan.episodes
    stops = [e for e in eps if e.at_rest]
    incumbents = incumbents or {}
    out = _tune_points(plan, executor, progress, on_result, [e for e in eps if not e.at_rest], None, incumbents)
    if stops:
        motion = motion_tables(plan, [*(kept or []), *out])
        out += _tune_points(plan, executor, progress, on_result, stops, motion, incumbents)
        out = no_motion_spoils_its_stop(plan, no_stop_worse_than_open_loop(out), kept or [])
    order = {e.name: i for i, e in enumerate(eps)}
    return sorted(out, key=lambda r: order[r.episode.name])
