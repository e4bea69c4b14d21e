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
"""
from __future__ import annotations

import math
import sys
import threading
import time
import traceback
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter as NodeParameter
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from hydrodamp_common.cli import refuse_existing
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError, TuningError
from hydrodamp_common.ros_runtime import SENSOR_QOS, loopback_default, seconds_of
from hydrodamp_controller.gain_schedule import DIRECTIONS, REST_TABLES

from .costs import Cost
from .episode import Episode
from .extremum_seeking import ExtremumSeeker
from .offline import Iteration, PointResult, converged, flat_note, gains_tuple
from .plan import TuningPlan, load_plan, select_episodes
from .results import (
    plot_history,
    schedule_from_results,
    table,
    write_history,
    write_schedule,
)

RATE_HZ = 500.0
LIMIT_FACTOR = 2.0          # default vibration limit: this times the open-loop episode's largest deviation
TUNER_LEVER = "/hydrodamp/tuner/joy"
# The lever is played at 100 Hz from its own thread on absolute deadlines, an episode starting on
# one, each sample the profile at the sample's own time (LiveTuner._lever_loop). From an executor
# timer, in the process that also takes the targets' 1000 messages/s, the excavator's one-second
# lowering before a stop lasted 1.000-1.105 s (bag stamps), and 10 ms of motion moves its final
# angle by 0.15 deg, half the stop cost's tolerance.
LEVER_PERIOD_S = 0.01
LEVER_OVERRUN = 10            # periods late: the missed deadlines are skipped (on the same grid)
ENABLE = "/hydrodamp/tuning/enable"


@dataclass
class LiveSettings:
    controller: str = "/hydrodamp_controller"
    reset: str = "sim"                         # sim | operator
    vibration_limit: float | None = None       # target's unit, deviation from the first sample; None: LIMIT_FACTOR x open loop
    timeout: float = 30.0                      # s, for services and the first target sample
    settle_s: float = 0.5                      # s at zero lever after the reset, before the episode
    angle_topic: str = "/hydrodamp/sim/joint_states"
    iterations: int = 0                        # 0: the plan's
    hold_enable: bool = False                  # simulator: the tuner holds the dead-man itself
    sim_time: bool = False                     # simulator on /clock (lockstep): lever and episodes go by it
    enable_wait_s: float = 600.0               # how long to wait for the operator's enable
    authority_ramp: int = 5                    # episodes over which authority rises to the plan's
    authority_start: float = 0.3               # of the plan's authority, at the first episode
    start_schedule: str = ""                   # --from: the offline schedule the points start at
    dither: float = 1.0                        # the plan's alpha times this (0.25 with --from)
    confirm: int = 0                           # re-runs of the start and the best gains
    log: object = field(default=sys.stderr)


class LiveTuner(Node):
    """The tuner's ROS side: lever publisher, target recorder, parameter and reset clients."""

    def __init__(self, plan: TuningPlan, settings: LiveSettings):
        super().__init__("hydrodamp_tuner", parameter_overrides=[NodeParameter("use_sim_time", value=True)]
                         if settings.sim_time else [])
        self.plan, self.cfg = plan, settings
        self.machine = load_machine(resolve_config(plan.machine))
        self.names = self.machine.section_names
        self.k = self.names.index(plan.section)
        self.lock = threading.Lock()
        self.targets = sorted(set().union(*(e.cost.targets() for e in plan.episodes)))
        self.samples: dict[str, list[tuple[float, float]]] = {t: [] for t in self.targets}
        self.first: dict[str, float] = {}
        self.recording = False
        self.tables = DIRECTIONS
        self.peak = 0.0               # the limit signal's largest deviation in this episode
        self.aborted = threading.Event()
        self.profile = None
        self.pending = None                      # the profile the next lever deadline starts
        self.t_start = 0.0                      # the deadline the profile started on (now())
        self.t0_stamp = 0.0
        self.limit = math.inf if settings.vibration_limit is None else settings.vibration_limit
        self.pub_joy = self.create_publisher(Joy, TUNER_LEVER, 10)
        # the dead-man: what the operator holds (or, on the simulator, the tuner itself)
        self.enable_held, self.t_enable = False, -math.inf
        self.create_subscription(Bool, ENABLE, self.on_enable, SENSOR_QOS)
        self.pub_enable = self.create_publisher(Bool, ENABLE, 10) if settings.hold_enable else None
        sec = plan.section
        for target in self.targets:
            if target == "angle":
                angle_name = self.machine.sections[self.k].joint.angle_name

                def on_js(m, name=angle_name):
                    if name in m.name:
                        self.on_sample("angle", m.header.stamp, math.degrees(m.position[list(m.name).index(name)]))
                self.create_subscription(JointState, settings.angle_topic, on_js, SENSOR_QOS)
            elif target == "accelerometer":
                accs = self.machine.sensors.accelerometers
                if not accs:
                    raise ConfigError("cost.target", target, f"{self.machine.name} has no accelerometer")
                self.create_subscription(Imu, f"/hydrodamp/{accs[0].name}/imu",
                                         lambda m: self.on_sample("accelerometer", m.header.stamp, m.linear_acceleration.y),
                                         SENSOR_QOS)
            else:
                side = "raise" if target == "p_raise" else "lower"
                self.create_subscription(FluidPressure, f"/hydrodamp/{sec}/pressure/{side}",
                                         lambda m, tg=target: self.on_sample(tg, m.header.stamp, m.fluid_pressure / 1e5),
                                         SENSOR_QOS)
        ctl = settings.controller.rstrip("/")
        self.set_client = self.create_client(SetParameters, f"{ctl}/set_parameters")
        self.get_client = self.create_client(GetParameters, f"{ctl}/get_parameters")
        self.reset_client = self.create_client(Trigger, "/hydrodamp/sim/reset")
        # started last: publish_joy reads the enable's publisher and state, and under load the thread
        # ran its first period before the constructor had made them (AttributeError, the enable never
        # held, the tuner waiting enable_wait_s for it)
        self.lever_stop = threading.Event()
        self.lever_error: BaseException | None = None
        self.lever_thread = threading.Thread(target=self._lever_loop, name="tuner_lever", daemon=True)
        self.lever_thread.start()

    # -- ROS callbacks (executor thread) ----------------------------------------------------------
    def on_enable(self, msg: Bool) -> None:
        self.enable_held, self.t_enable = bool(msg.data), time.monotonic()

    def enabled(self) -> bool:
        """The dead-man held, and said so within the controller's timeout."""
        return self.enable_held and time.monotonic() - self.t_enable <= 0.3

    def now(self) -> float:
        """The episode's clock, s: the simulator's /clock with ``sim_time``, else the wall's."""
        return self.get_clock().now().nanoseconds * 1e-9 if self.cfg.sim_time else time.monotonic()

    def _lever_loop(self) -> None:
        """publish_joy on a grid of absolute deadlines of :meth:`now` (on /clock polled: simulated
        time runs at the graph's pace). A new episode starts on a deadline, so the profile's edges,
        at multiples of the period, fall on deadlines; a late wake-up publishes the profile at its
        own time, and missed deadlines are skipped on the same grid."""
        next_t = self.now()
        while not self.lever_stop.is_set():
            next_t += LEVER_PERIOD_S
            delay = next_t - self.now()
            if self.cfg.sim_time:
                while delay > 0.0 and not self.lever_stop.is_set():
                    time.sleep(min(delay, 5e-4))
                    delay = next_t - self.now()
            elif delay > 0.0:
                time.sleep(delay)
            if delay < -LEVER_OVERRUN * LEVER_PERIOD_S:
                next_t += LEVER_PERIOD_S * math.floor(-delay / LEVER_PERIOD_S)
            try:
                self.publish_joy(next_t)
            except Exception as e:
                if not rclpy.ok():      # the context shutting down under the thread
                    return
                self.lever_error = e    # the tuning thread raises it (check_lever), not waits on
                traceback.print_exc(file=self.cfg.log)
                return

    def check_lever(self) -> None:
        """Raises TuningError if the lever thread has died: without it no lever and, with
        ``--hold-enable``, no enable reaches the controller, and every wait would run to its timeout."""
        if not self.lever_thread.is_alive() and not self.lever_stop.is_set():
            raise TuningError(f"the lever thread ({TUNER_LEVER}) failed: {self.lever_error!r}")

    def close(self) -> None:
        """Stop the lever thread (before the node is destroyed)."""
        self.lever_stop.set()
        self.lever_thread.join(timeout=1.0)

    def publish_joy(self, deadline: float) -> None:
        if self.pub_enable is not None:
            self.pub_enable.publish(Bool(data=True))
        msg = Joy()
        msg.header.stamp = self.get_clock().now().to_msg()
        with self.lock:
            if self.pending is not None:            # the episode starts on this deadline
                self.profile, self.t_start, self.pending = self.pending, deadline, None
            prof, t = self.profile, self.now() - self.t_start
        if prof is None or self.aborted.is_set() or t > prof.duration or not self.enabled():
            msg.axes = [0.0] * len(self.names)
        else:
            msg.axes = [float(c) for c in prof.command(t, self.names)]
        self.pub_joy.publish(msg)

    def on_sample(self, target: str, stamp, value: float) -> None:
        if not self.recording:
            return
        t = seconds_of(stamp) - self.t0_stamp
        with self.lock:
            self.samples[target].append((t, value))
        first = self.first.setdefault(target, value)
        if target == self.limit_target:
            self.peak = max(self.peak, abs(value - first))
            if self.peak > self.limit:
                self.aborted.set()

    # -- calls from the tuning thread --------------------------------------------------------------
    def _call(self, client, request, what: str):
        if not client.wait_for_service(timeout_sec=self.cfg.timeout):
            raise TuningError(f"{what}: service {client.srv_name} not available after {self.cfg.timeout:g} s")
        fut = client.call_async(request)
        end = time.monotonic() + self.cfg.timeout
        while not fut.done():
            if time.monotonic() > end:
                raise TuningError(f"{what}: no answer from {client.srv_name} in {self.cfg.timeout:g} s")
            time.sleep(0.005)
        return fut.result()

    def param_names(self) -> list[str]:
        """The tables the point's gains go to, as in-process (``offline.point_schedule``): both moving
        tables for a motion, both rest tables for a stop (the controller's schedule must have them)."""
        return [f"gains.{self.plan.section}.{d}.{g}" for d in self.tables for g in ("P", "I", "D")]

    def set_authority(self, value: float) -> None:
        req = SetParameters.Request()
        req.parameters = [Parameter(name="authority", value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                                           double_value=float(value)))]
        res = self._call(self.set_client, req, "set authority")
        if not res.results[0].successful:
            raise TuningError(f"the controller refused authority {value:g}: {res.results[0].reason}")

    def set_gains(self, gains) -> dict[str, float]:
        """Both directions' P, I, D on the controller (like the in-process backend); read back."""
        g = gains_tuple([b.name for b in self.plan.gains], gains)
        values = {n: g[i % 3] for i, n in enumerate(self.param_names())}
        req = SetParameters.Request()
        req.parameters = [Parameter(name=n, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v))
                          for n, v in values.items()]
        res = self._call(self.set_client, req, "set gains")
        bad = [r.reason for r in res.results if not r.successful]
        if bad:
            raise TuningError(f"the controller refused the gains: {bad[0]}")
        got = self.get_gains()
        if any(abs(got[n] - v) > 1e-12 for n, v in values.items()):
            raise TuningError(f"the controller reports {got}, not the gains just set {values}")
        return got

    def get_gains(self) -> dict[str, float]:
        req = GetParameters.Request(names=self.param_names())
        res = self._call(self.get_client, req, "read gains")
        return {n: v.double_value for n, v in zip(self.param_names(), res.values)}

    def wait_ready(self) -> None:
        """Before the first episode: the controller listens to the lever, and every target flows
        (an open-loop episode played before discovery finished would be a wrong reference)."""
        end = time.monotonic() + self.cfg.timeout
        while self.pub_joy.get_subscription_count() == 0:
            self.check_lever()
            if time.monotonic() > end:
                raise TuningError(f"nobody subscribes to {TUNER_LEVER} after {self.cfg.timeout:g} s: is the "
                                  "controller running with commissioning:=true?")
            time.sleep(0.05)
        self.t0_stamp = self.get_clock().now().nanoseconds * 1e-9
        with self.lock:
            self.samples = {t: [] for t in self.targets}
        self.recording = True
        try:
            while not all(self.samples[t] for t in self.targets):
                self.check_lever()
                if time.monotonic() > end:
                    missing = [t for t in self.targets if not self.samples[t]]
                    raise TuningError(f"no samples of the target(s) {', '.join(missing)} after {self.cfg.timeout:g} s")
                time.sleep(0.05)
        finally:
            self.recording = False
        time.sleep(1.0)           # discovery settles for the controller's own subscriptions too

    def wait_enable(self) -> None:
        """Until the operator holds the enable (the episode is theirs to start)."""
        if self.enabled():
            return
        print("hold the tuning enable to start the episode", file=self.cfg.log, flush=True)
        end = time.monotonic() + self.cfg.enable_wait_s
        while not self.enabled():
            self.check_lever()
            if time.monotonic() > end:
                raise TuningError(f"the enable ({ENABLE}) was not held within {self.cfg.enable_wait_s:g} s")
            time.sleep(0.02)
        time.sleep(0.1)         # the controller has seen it too (its own subscription)

    def reset_machine(self) -> None:
        if self.cfg.reset == "sim":
            res = self._call(self.reset_client, Trigger.Request(), "reset the simulator")
            if not res.success:
                raise TuningError(f"simulator reset failed: {res.message}")
        else:
            print("put the machine at the episode's start, then press Enter", file=self.cfg.log, flush=True)
            sys.stdin.readline()
        time.sleep(self.cfg.settle_s)

    @property
    def limit_target(self) -> str:
        """The signal the vibration limit watches: the accelerometer if the cost uses it, else the first."""
        return "accelerometer" if "accelerometer" in self.targets else self.targets[0]

    def run_episode(self, ep: Episode) -> tuple[np.ndarray, dict[str, np.ndarray], bool]:
        """Play the episode's lever and record the targets; (t, signals on a 500 Hz grid, aborted).
        Repeated (after the reset) while the enable is released during it."""
        while True:
            self.reset_machine()
            self.wait_enable()
            t, sig, aborted, released = self._play(ep)
            if not released:
                return t, sig, aborted
            print(f"{ep.name}: the enable was released during the episode: dropped, it runs again",
                  file=self.cfg.log, flush=True)

    def _play(self, ep: Episode):
        self.aborted.clear()
        self.peak = 0.0
        released = False
        with self.lock:
            self.samples = {t: [] for t in self.targets}
        self.first = {}
        self.t0_stamp = self.get_clock().now().nanoseconds * 1e-9
        with self.lock:
            self.pending = ep.profile
        self.recording = True
        end = self.now() + ep.profile.duration + LEVER_PERIOD_S
        while self.now() < end and not self.aborted.is_set():
            self.check_lever()
            if not self.enabled():
                released = True
                break
            time.sleep(0.01)
        self.recording = False
        with self.lock:
            self.profile = self.pending = None
            raw = {k: (np.array(sorted(v)) if v else np.zeros((0, 2))) for k, v in self.samples.items()}
        t = np.arange(0.0, ep.profile.duration, 1.0 / RATE_HZ)
        out = {}
        if released:
            return t, out, False, True
        if self.aborted.is_set():         # stopped early: no cost is taken from it
            return t, out, True, False
        for k, s in raw.items():
            if len(s) < 10:
                raise TuningError(f"{ep.name}: only {len(s)} samples of the target '{k}' arrived")
            out[k] = np.interp(t, s[:, 0], s[:, 1])
        return t, out, False, False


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


def _stats(values: list[float]) -> tuple[float, float]:
    return float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else 0.0


CONFIRM_P = 0.1     # the result is written if a lower mean cost than the start's is this unlikely by chance


def confirmed_better(start: list[float], result: list[float]) -> tuple[bool, float]:
    """Whether the result's re-runs cost less than the start's beyond their spread: Welch's
    one-sided t-test (scipy.stats.ttest_ind, unequal variances) at CONFIRM_P; (better, p).

    Welch's test, not "the means apart by more than both standard deviations": a start on a cliff
    edge (the excavator's stop at gains that sink the boom with a sample more latency) scores 0.14
    in one episode and 0.6 in the next, and that spread of its own kept it against a result at
    0.131 +/- 0.001. With one run each there is no spread: a lower cost is taken as it is."""
    from scipy.stats import ttest_ind
    if min(len(start), len(result)) < 2:
        return float(np.mean(result)) < float(np.mean(start)), math.nan
    p = float(ttest_ind(result, start, equal_var=False, alternative="less").pvalue)
    if math.isnan(p):                        # both without spread
        return float(np.mean(result)) < float(np.mean(start)), math.nan
    return p < CONFIRM_P, p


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
    cost = Cost(ep.cost, t, sig, ep.t_window)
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
        (m0, s0), (m1, s1) = _stats(runs["start"]), _stats(runs["result"])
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
    if args.from_schedule:
        from hydrodamp_controller.gain_schedule import load_schedule
        machine = load_machine(resolve_config(plan.machine))
        schedule = load_schedule(resolve_config(args.from_schedule), machine.section_names, allow_flagged=True)
    dither = args.dither if args.dither is not None else (0.25 if schedule is not None else 1.0)
    settings = LiveSettings(controller=args.controller, reset=args.reset, vibration_limit=args.vibration_limit,
                            timeout=args.timeout_s, iterations=args.iterations, angle_topic=args.angle_topic,
                            hold_enable=args.hold_enable, sim_time=args.sim_time, authority_ramp=args.authority_ramp,
                            authority_start=args.authority_start, start_schedule=args.from_schedule,
                            dither=dither, confirm=args.confirm)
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
            sched = schedule_from_results(plan, node.names, node.machine.name, results)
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
