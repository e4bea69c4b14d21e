"""The live backend: seed Table 3 over ROS, on the simulator node or on a real machine (CAN bridge).

Per iteration: put the machine at the episode's start (``/hydrodamp/sim/reset``, std_srvs/Trigger,
or, on hardware, the operator repositions it and presses Enter), set the gains on the controller
node through its parameter service (``gains.<section>.<raise|lower>.<P|I|D>``, read back to check
they took), play the episode's lever profile on the tuner's own lever topic ``/hydrodamp/tuner/joy``
at 100 Hz, record the target topics, and score them. The open-loop episode (zero gains) is the
reference every cost is normalised by, as in-process.

What keeps a machine safe (the controller runs with ``commissioning:=true``):

- **the dead-man**: an episode starts only while the enable (``/hydrodamp/tuning/enable``,
  std_msgs/Bool: the operator's button, over CAN on a machine) is held, and so is started by the
  operator; released, the controller withdraws the tuner's gains and passes the operator's lever
  through, the episode is dropped and run again when the enable is held again. On the simulator
  ``--hold-enable`` lets the tuner hold it itself.
- **one lever source**: the tuner's lever goes to its own topic, which the controller takes instead
  of the operator's only while the enable is held.
- **the vibration limit**: an episode whose limit signal (the accelerometer if the cost uses it,
  else its first target) deviates from its first sample by more than ``--vibration-limit`` (default:
  ``LIMIT_FACTOR`` times what the open-loop episode reached) stops at once (lever to zero), the last
  safe gains are restored, and the seeker gets twice the open loop's cost.
- **authority ramp**: the first ``--authority-ramp`` episodes run at a reduced ``authority``
  (from ``--authority-start`` of the plan's, rising linearly to it).

Live episodes are few and noisy, so ``--from SCHEDULE`` starts each point at the offline
(calibrated) schedule's gains with a small dither (``--dither``: a fraction of the plan's alpha),
and ``--confirm N`` re-runs the starting gains and the best gains found N times each: the result is
written only if its mean cost is lower than the start's beyond their spread (:func:`confirmed_better`,
else the start's gains are kept, and the note says so).

Targets (every target the cost uses): ``angle`` from ``--angle-topic`` (the simulator's truth
``/hydrodamp/sim/joint_states`` by default; ``/hydrodamp/joint_states`` for a machine's angle
sensors), ``accelerometer`` from ``/hydrodamp/<name>/imu`` (``linear_acceleration.y``), ``p_raise`` /
``p_lower`` from the section's pressure topics, on a uniform 500 Hz grid by their stamps.

Here: the procedure per point and the ``tuner live`` command; the node in :mod:`.live_node`, the
lever thread in :mod:`.lever_source`, the confirmation's statistics in :mod:`.live_statistics`.
"""

from __future__ import annotations

import sys
import threading
from dataclasses import replace
from pathlib import Path

import numpy as np
import rclpy

from hydrodamp_common.cli import refuse_existing
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError, TuningError
from hydrodamp_common.ros_runtime import loopback_default
from hydrodamp_controller.gain_schedule import DIRECTIONS, REST_TABLES

from .costs import Cost, judged_from_t1
from .episode import Episode
from .extremum_seeking import ExtremumSeeker
from .live_node import LIMIT_FACTOR, LiveSettings, LiveTuner
from .live_statistics import confirmed_better, mean_std
from .offline import EpisodeScorer, Iteration, PointResult, converged, flat_note
from .plan import TuningPlan, load_plan, select_episodes
from .results import (
    plot_history,
    results_from_schedule,
    schedule_from_results,
    table,
    write_history,
    write_schedule,
)
from .safe_bayes import SafeBayes, model_prior


def start_gains(plan: TuningPlan, schedule, ep: Episode) -> np.ndarray:
    """The gains (plan order) a schedule gives the episode's point, as the controller looks them up."""
    from hydrodamp_controller.gain_schedule import AXES, AXIS_SCALE
    point = np.zeros(len(AXES))
    point[AXES.index("load_kg")] = ep.load
    point[AXES.index("current")] = 0.0 if ep.at_rest else ep.current
    point[AXES.index("angle_deg")] = (ep.angle_deg or 0.0) * AXIS_SCALE["angle_deg"]
    tables = schedule.tables[plan.section]
    table = ep.direction if ep.direction in tables else ep.direction.removeprefix("rest_after_")
    gains, _ = tables[table].lookup(point)
    full = dict(zip(("P", "I", "D"), gains))
    return np.array([min(max(full[b.name], b.lower), b.upper) for b in plan.gains])


def model_score(plan: TuningPlan, description: str, ep: Episode, schedule=None):
    """gains -> J / J_ol of the episode in-process on ``description`` (a stop behind the moving
    tables ``schedule`` holds, as the controller node runs it)."""
    machine = load_machine(resolve_config(description))
    motion = None
    if ep.at_rest and schedule is not None:
        motion = {d: t for d, t in schedule.tables[plan.section].items() if d in DIRECTIONS}
    scorer = EpisodeScorer(plan, machine, ep, motion)
    return lambda g: scorer(np.asarray(g, float)) / scorer.open_loop_cost


WORSE_THAN_ZERO = 0.1   # --method gp: start gains costing more than zero gains' J/J_ol by this start from zero


def tune_point_live(node: LiveTuner, ep: Episode, log=sys.stderr, schedule=None) -> PointResult:
    """One point: the open-loop reference, the search (from zero, or from ``schedule``'s gains with
    a small dither), and with ``confirm`` the start's and the result's re-runs."""
    plan, cfg = node.plan, node.cfg
    node.tables = REST_TABLES if ep.at_rest else DIRECTIONS
    names = [b.name for b in plan.gains]
    max_it = cfg.iterations or plan.max_iterations
    zero = np.zeros(len(names))
    node.set_gains(zero)
    node.wait_ready()
    t, sig, aborted = node.run_episode(ep)
    if aborted:
        raise TuningError(f"{ep.name}: the open-loop episode already exceeds the vibration limit")
    cost = Cost(judged_from_t1(ep.cost), t, sig, ep.t_window)
    j_ol = cost(t, sig)
    if not j_ol > 0.0:
        raise TuningError(f"{ep.name}: the open-loop cost is {j_ol}: nothing to damp")
    if cfg.vibration_limit is None:
        node.limit = LIMIT_FACTOR * node.peak
    episodes = 1
    print(f"{ep.name}: open loop J = {j_ol:.4g}; vibration limit {node.limit:.3g} on {node.limit_target}",
          file=log, flush=True)
    g0 = start_gains(plan, schedule, ep) if schedule is not None else zero
    # one search, the seed's linear one: on a machine every episode is a real motion (the offline
    # tuner's second, fine search of a gain with a ``scale`` would double them)
    bounds = [replace(b.linear(), start=float(v)) for b, v in zip(plan.gains, g0)]
    alpha = plan.es.alpha * cfg.dither
    es = ExtremumSeeker(bounds, replace(plan.es, alpha=alpha, alpha_min=min(plan.es.alpha_min, alpha)))
    authority = plan.supervisor.authority

    def run(g, k: int | None = None) -> tuple[float, bool]:
        """One episode at gains g: (J / J_ol, aborted); authority ramped for search iteration k."""
        nonlocal episodes
        share = 1.0 if k is None or cfg.authority_ramp <= 1 else \
            cfg.authority_start + (1.0 - cfg.authority_start) * min(1.0, (k - 1) / (cfg.authority_ramp - 1))
        node.set_authority(share * authority)
        node.set_gains(g)
        t, sig, aborted = node.run_episode(ep)
        episodes += 1
        if aborted:
            node.set_gains(safe)
            print(f"{ep.name}: vibration limit exceeded with {dict(zip(names, g))}; restored {dict(zip(names, safe))}",
                  file=log, flush=True)
            return 2.0, True
        return min(cost(t, sig) / j_ol, 1e3), False

    history: list[Iteration] = []
    safe = g0.copy()
    is_converged = False
    if cfg.method == "gp":
        first = None
        if np.any(g0 != 0.0):
            # the --from gains may ring more here than none at all (a description of another
            # structure than the machine tuned them): then the search, its safe set and the
            # confirmation start from zero gains, the reference the open-loop episode measured
            first = (g0.copy(), *run(g0))
            history.append(Iteration(1, first[0], first[1], first[0]))
            print(f"{ep.name} it 1/{max_it}: " + ", ".join(f"{n}*={v:.4g}" for n, v in zip(names, g0))
                  + f" J/J_ol {first[1]:.3f} (the start's gains)", file=log, flush=True)
            if first[2] or first[1] > 1.0 + WORSE_THAN_ZERO:
                print(f"{ep.name}: the start's gains cost J/J_ol {first[1]:.3f} here"
                      f"{' (vibration limit)' if first[2] else ''}, worse than zero gains: the search starts from "
                      f"zero gains", file=log, flush=True)
                g0 = zero.copy()
                safe = g0.copy()
        prior = None
        if cfg.prior_machine:
            print(f"{ep.name}: the prior mean from {cfg.prior_machine}, in-process", file=log, flush=True)
            prior = model_prior(model_score(plan, cfg.prior_machine, ep, schedule), plan.gains, g0)
        sb = SafeBayes([b.linear() for b in plan.gains], g0, prior)
        if first is not None and np.array_equal(first[0], g0):
            sb.observe(first[0], first[1])       # the first of the start's repeats
        # (gains set aside as worse than none are not modelled: one episode at many times the open
        # loop's cost would set the model's amplitude, and no gains would look safe)
        for k in range(len(history) + 1, max_it + 1):
            g = sb.propose()
            if g is None:
                print(f"{ep.name}: no candidate the model holds safe is left to try", file=log, flush=True)
                is_converged = True
                break
            # at the plan's authority from the first episode: the model needs every run at the same
            # loop, and its safe set, not a ramp, keeps the runs near what the start already costs
            jn, aborted = run(g)
            if not aborted:
                safe = g.copy()
            sb.observe(g, jn)
            history.append(Iteration(k, g, jn, sb.best()))
            print(f"{ep.name} it {k}/{max_it}: " + ", ".join(f"{n}*={v:.4g}" for n, v in zip(names, g))
                  + f" J/J_ol {jn:.3f} (model's best {float(sb.predict(sb.best())[0][0]):.3f}"
                  + ("" if prior is None else f"; prior mean {'the description' if sb.use_prior else 'set aside'}")
                  + ")", file=log, flush=True)
        result = sb.best()
        note = ""
        j_result = float(sb.predict(result)[0][0])
    else:
        for k in range(1, max_it + 1):
            g = es.gains()
            jn, aborted = run(g, k)
            if not aborted:
                safe = g.copy()
            es.update(jn)
            history.append(Iteration(k, g, jn, es.estimate()))
            print(f"{ep.name} it {k}/{max_it}: " + ", ".join(f"{n}*={v:.4g}" for n, v in zip(names, g))
                  + f" J/J_ol {jn:.3f}", file=log, flush=True)
            if k >= plan.min_iterations and converged(history, plan.window, plan.tolerance, [b.linear() for b in plan.gains]):
                is_converged = True
                break
        # the seeker's estimate averages over its episodes; a single best episode is luck as often as not
        result = es.estimate()
        note = flat_note(history)
        j_result = float(np.mean([it.cost for it in history[-min(5, len(history)):]]))
    if cfg.confirm:
        runs = {"start": [], "result": []}
        for _ in range(cfg.confirm):            # interleaved: a drift of the machine hits both alike
            runs["start"].append(run(g0)[0])
            runs["result"].append(run(result)[0])
        (m0, s0), (m1, s1) = mean_std(runs["start"]), mean_std(runs["result"])
        better, p = confirmed_better(runs["start"], runs["result"])
        verdict = (f"confirmed over {cfg.confirm} runs each: J/J_ol {m1:.3f} +/- {s1:.3f} against the start's "
                   f"{m0:.3f} +/- {s0:.3f} (Welch p {p:.3f}): "
                   + ("written" if better else "not better beyond the spread, the start's gains kept"))
        print(f"{ep.name}: {verdict}", file=log, flush=True)
        note = "; ".join(n for n in (note, verdict) if n)
        if not better:
            result, j_result = g0.copy(), m0
        else:
            j_result = m1
    node.set_authority(authority)
    node.set_gains(result)
    print(f"{ep.name}: {episodes} episodes", file=log, flush=True)
    return PointResult(ep, names, result, j_result * j_ol, j_ol, len(history), is_converged and not flat_note(history),
                       history, note=note)


def main(args) -> int:
    """``tuner live``: tune the selected points of a plan against running nodes."""
    plan = load_plan(args.plan)
    eps = select_episodes(plan, args.points)
    if args.hold_enable and args.reset != "sim":
        raise ConfigError("--hold-enable", True, "only on the simulator (--reset sim): on a machine the operator holds the enable")
    schedule = None
    kept: list[PointResult] = []
    if args.from_schedule:
        from hydrodamp_controller.gain_schedule import load_schedule
        machine = load_machine(resolve_config(plan.machine))
        schedule = load_schedule(resolve_config(args.from_schedule), machine.section_names, allow_flagged=True)
        # the points not tuned now keep the --from schedule's gains: a schedule written with them at
        # zero would undo every stop the offline tuning damped
        selected = {e.name for e in eps}
        kept = [r for r in results_from_schedule(plan, schedule) if r.episode.name not in selected]
    dither = args.dither if args.dither is not None else (0.25 if schedule is not None else 1.0)
    settings = LiveSettings(controller=args.controller, reset=args.reset, vibration_limit=args.vibration_limit,
                            timeout=args.timeout_s, iterations=args.iterations, angle_topic=args.angle_topic,
                            hold_enable=args.hold_enable, sim_time=args.sim_time, authority_ramp=args.authority_ramp,
                            authority_start=args.authority_start, start_schedule=args.from_schedule,
                            dither=dither, confirm=args.confirm, method=args.method,
                            prior_machine=args.prior_machine)
    out = Path(args.out)
    refuse_existing(out / "schedule.yaml", args.force, "out")
    out.mkdir(parents=True, exist_ok=True)
    loopback_default()
    # the lever thread must get the GIL back promptly from the executor's callbacks (default 5 ms)
    sys.setswitchinterval(2e-4)
    rclpy.init()
    node = LiveTuner(plan, settings)
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(node)
    spin = threading.Thread(target=executor.spin, daemon=True)
    spin.start()
    results: list[PointResult] = []
    rc = 0
    try:
        for ep in eps:
            r = tune_point_live(node, ep, schedule=schedule)
            results.append(r)
            write_history(out / f"{ep.name}.csv", r)
            plot_history(out / f"{ep.name}.png", r)
            sched = schedule_from_results(plan, node.names, node.machine.name, kept + results)
            write_schedule(out / "schedule.yaml", sched, f"# Gain schedule written by hydrodamp_tuner (live) from {plan.source}.\n")
    except KeyboardInterrupt:
        rc = 1
        print(f"\ninterrupted: {len(results)} finished point(s) kept in {out / 'schedule.yaml'}", file=sys.stderr)
    except TuningError as e:
        rc = 1
        print(f"tuner live: {e}", file=sys.stderr)
    finally:
        # stop the spin thread before anything is destroyed: a thread left inside the executor's
        # wait when the interpreter exits aborts the process ("terminate called ...")
        node.close()
        executor.shutdown(timeout_sec=5.0)
        spin.join(timeout=5.0)
        node.destroy_node()
        rclpy.try_shutdown()
    if results:
        print(table(results))
    return rc
