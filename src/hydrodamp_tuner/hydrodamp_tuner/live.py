"""The live backend: seed Table 3 over ROS, on the simulator node or on a real machine (CAN bridge).

Per iteration: put the machine at the episode's start (``/hydrodamp/sim/reset``, std_srvs/Trigger,
or, on hardware, the operator repositions it and presses Enter), set the gains on the controller
node through its parameter service (``gains.<section>.<raise|lower>.<P|I|D>``, read back to check
they took), play the episode's lever profile on ``/hydrodamp/operator/joy`` at 100 Hz, record the
target topic, and score it. Iteration 1 runs zero gains: the open-loop reference, as in-process.

Target topics (every target the cost uses): ``psi`` from ``/hydrodamp/sim/joint_states`` (simulator truth; ``--angle-topic
/hydrodamp/joint_states`` for the machine's angle sensors), ``accelerometer`` from
``/hydrodamp/<name>/imu`` (``linear_acceleration.y``), ``p_raise`` / ``p_lower`` from the section's
pressure topics. Samples are put on a uniform 500 Hz grid by linear interpolation on their stamps.

Safety: when the accelerometer (or, if the cost does not use it, its first target) leaves
``--vibration-limit`` (its deviation from the episode's first sample, in the target's unit) the episode stops at once (lever to zero), the last safe gains (the
last set whose episode stayed inside the limit; zero at first) are restored on the controller, and
the seeker gets a cost of twice the open loop's, so it moves away from those gains.
"""
from __future__ import annotations

import math
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_srvs.srv import Trigger

from hydrodamp_common.cli import refuse_existing
from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError, TuningError
from hydrodamp_common.ros_runtime import SENSOR_QOS, loopback_default, seconds_of
from hydrodamp_controller.gain_schedule import DIRECTIONS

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


@dataclass
class LiveSettings:
    controller: str = "/hydrodamp_controller"
    reset: str = "sim"                         # sim | operator
    vibration_limit: float = math.inf          # target's unit, deviation from the first sample
    timeout: float = 30.0                      # s, for services and the first target sample
    settle_s: float = 0.5                      # s at zero lever after the reset, before the episode
    angle_topic: str = "/hydrodamp/sim/joint_states"
    iterations: int = 0                        # 0: the plan's
    log: object = field(default=sys.stderr)


class LiveTuner(Node):
    """The tuner's ROS side: lever publisher, target recorder, parameter and reset clients."""

    def __init__(self, plan: TuningPlan, settings: LiveSettings):
        super().__init__("hydrodamp_tuner")
        self.plan, self.cfg = plan, settings
        self.machine = load_machine(resolve_config(plan.machine))
        self.names = self.machine.section_names
        self.k = self.names.index(plan.section)
        self.lock = threading.Lock()
        self.targets = sorted(set().union(*(e.cost.targets() for e in plan.episodes)))
        self.samples: dict[str, list[tuple[float, float]]] = {t: [] for t in self.targets}
        self.first: dict[str, float] = {}
        self.recording = False
        self.aborted = threading.Event()
        self.profile = None
        self.t0 = 0.0
        self.t0_stamp = 0.0
        self.pub_joy = self.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
        self.create_timer(0.01, self.publish_joy)
        sec = plan.section
        for target in self.targets:
            if target == "psi":
                angle_name = self.machine.sections[self.k].joint.angle_name

                def on_js(m, name=angle_name):
                    if name in m.name:
                        self.on_sample("psi", m.header.stamp, math.degrees(m.position[list(m.name).index(name)]))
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

    # -- ROS callbacks (executor thread) ----------------------------------------------------------
    def publish_joy(self) -> None:
        msg = Joy()
        msg.header.stamp = self.get_clock().now().to_msg()
        with self.lock:
            prof, t0 = self.profile, self.t0
        t = time.monotonic() - t0
        if prof is None or self.aborted.is_set() or t > prof.duration:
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
        if target == self.limit_target and abs(value - first) > self.cfg.vibration_limit:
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
        return [f"gains.{self.plan.section}.{d}.{g}" for d in DIRECTIONS for g in ("P", "I", "D")]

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
            if time.monotonic() > end:
                raise TuningError(f"nobody subscribes to /hydrodamp/operator/joy after {self.cfg.timeout:g} s")
            time.sleep(0.05)
        self.t0_stamp = self.get_clock().now().nanoseconds * 1e-9
        with self.lock:
            self.samples = {t: [] for t in self.targets}
        self.recording = True
        try:
            while not all(self.samples[t] for t in self.targets):
                if time.monotonic() > end:
                    missing = [t for t in self.targets if not self.samples[t]]
                    raise TuningError(f"no samples of the target(s) {', '.join(missing)} after {self.cfg.timeout:g} s")
                time.sleep(0.05)
        finally:
            self.recording = False
        time.sleep(1.0)           # discovery settles for the controller's own subscriptions too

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
        """Play the episode's lever and record the targets; (t, signals on a 500 Hz grid, aborted)."""
        self.aborted.clear()
        with self.lock:
            self.samples = {t: [] for t in self.targets}
        self.first = {}
        self.t0_stamp = self.get_clock().now().nanoseconds * 1e-9
        with self.lock:
            self.t0, self.profile = time.monotonic(), ep.profile
        self.recording = True
        end = time.monotonic() + ep.profile.duration
        while time.monotonic() < end and not self.aborted.is_set():
            time.sleep(0.01)
        self.recording = False
        with self.lock:
            self.profile = None
            raw = {k: (np.array(sorted(v)) if v else np.zeros((0, 2))) for k, v in self.samples.items()}
        t = np.arange(0.0, ep.profile.duration, 1.0 / RATE_HZ)
        out = {}
        for k, s in raw.items():
            if len(s) < 10:
                raise TuningError(f"{ep.name}: only {len(s)} samples of the target '{k}' arrived")
            out[k] = np.interp(t, s[:, 0], s[:, 1])
        return t, out, self.aborted.is_set()


def tune_point_live(node: LiveTuner, ep: Episode, log=sys.stderr) -> PointResult:
    plan = node.plan
    names = [b.name for b in plan.gains]
    max_it = node.cfg.iterations or plan.max_iterations
    zero = np.zeros(len(names))
    node.set_gains(zero)
    node.wait_ready()
    node.reset_machine()
    t, sig, aborted = node.run_episode(ep)
    if aborted:
        raise TuningError(f"{ep.name}: the open-loop episode already exceeds the vibration limit")
    cost = Cost(ep.cost, t, sig, ep.t_step)
    j_ol = cost(t, sig)
    if not j_ol > 0.0:
        raise TuningError(f"{ep.name}: the open-loop cost is {j_ol}: nothing to damp")
    print(f"{ep.name}: open loop J = {j_ol:.4g}", file=log, flush=True)
    # one search, the seed's linear one: on a machine every episode is a real motion (the offline
    # tuner's second, fine search of a gain with a ``scale`` would double them)
    linear = [b.linear() for b in plan.gains]
    es = ExtremumSeeker(linear, plan.es)
    history: list[Iteration] = []
    safe, best_g, best_j = zero.copy(), zero.copy(), j_ol
    is_converged = False
    for k in range(1, max_it + 1):
        g = es.gains()
        node.set_gains(g)
        node.reset_machine()
        t, sig, aborted = node.run_episode(ep)
        if aborted:
            node.set_gains(safe)
            jn = 2.0
            print(f"{ep.name} it {k}: vibration limit exceeded with {dict(zip(names, g))}; "
                  f"restored {dict(zip(names, safe))}", file=log, flush=True)
        else:
            j = cost(t, sig)
            jn = min(j / j_ol, 1e3)
            safe = g.copy()
            if j < best_j:
                best_g, best_j = g.copy(), j
        es.update(jn)
        history.append(Iteration(k, g, jn, es.estimate()))
        print(f"{ep.name} it {k}/{max_it}: " + ", ".join(f"{n}*={v:.4g}" for n, v in zip(names, g))
              + f" J/J_ol {jn:.3f}", file=log, flush=True)
        if k >= plan.min_iterations and converged(history, plan.window, plan.tolerance, linear):
            is_converged = True
            break
    # on a machine an episode is not exactly repeatable: keep the best gains an episode really ran
    node.set_gains(best_g)
    note = flat_note(history)
    return PointResult(ep, names, best_g, best_j, j_ol, len(history), is_converged and not note, history, note=note)


def main(args) -> int:
    """``tuner live``: tune the selected points of a plan against running nodes."""
    plan = load_plan(args.plan)
    eps = select_episodes(plan, args.points)
    settings = LiveSettings(controller=args.controller, reset=args.reset, vibration_limit=args.vibration_limit,
                            timeout=args.timeout_s, iterations=args.iterations)
    out = Path(args.out)
    refuse_existing(out / "schedule.yaml", args.force, "out")
    out.mkdir(parents=True, exist_ok=True)
    loopback_default()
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
            r = tune_point_live(node, ep)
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
        executor.shutdown(timeout_sec=5.0)
        spin.join(timeout=5.0)
        node.destroy_node()
        rclpy.try_shutdown()
    if results:
        print(table(results))
    return rc
