"""The live tuner's ROS side: the target recorder, the controller's parameter and the reset clients.

:class:`LiveTuner` plays an episode (the lever through :class:`~.lever_source.LeverSource`), records
its targets on a uniform 500 Hz grid by their stamps, sets and reads back the controller's gains and
authority, and resets the simulator or asks the operator to. What the procedure around it is and
what keeps the machine safe: :mod:`.live`.
"""
from __future__ import annotations

import math
import sys
import threading
import time
from dataclasses import dataclass, field

import numpy as np
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter as NodeParameter
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError, TuningError
from hydrodamp_common.ros_runtime import SENSOR_QOS, seconds_of
from hydrodamp_common.topics import (
    IMU,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SIM_JOINT_STATES,
    SIM_RESET,
    TUNER_JOY,
    TUNING_ENABLE,
)
from hydrodamp_controller.gain_schedule import DIRECTIONS

from .episode import Episode
from .lever_source import LEVER_PERIOD_S, LeverSource
from .offline import gains_tuple
from .plan import TuningPlan

RATE_HZ = 500.0
LIMIT_FACTOR = 2.0          # default vibration limit: this times the open-loop episode's largest deviation


@dataclass
class LiveSettings:
    controller: str = "/hydrodamp_controller"
    reset: str = "sim"                         # sim | operator
    vibration_limit: float | None = None       # target's unit, deviation from the first sample; None: LIMIT_FACTOR x open loop
    timeout: float = 30.0                      # s, for services and the first target sample
    settle_s: float = 0.5                      # s at zero lever after the reset, before the episode
    angle_topic: str = SIM_JOINT_STATES.pattern
    iterations: int = 0                        # 0: the plan's
    hold_enable: bool = False                  # simulator: the tuner holds the dead-man itself
    sim_time: bool = False                     # simulator on /clock (lockstep): lever and episodes go by it
    enable_wait_s: float = 600.0               # how long to wait for the operator's enable
    authority_ramp: int = 5                    # episodes over which authority rises to the plan's
    authority_start: float = 0.3               # of the plan's authority, at the first episode
    start_schedule: str = ""                   # --from: the offline schedule the points start at
    dither: float = 1.0                        # the plan's alpha times this (0.25 with --from)
    confirm: int = 0                           # re-runs of the start and the best gains
    method: str = "es"                         # es: the seed's extremum seeking; gp: safe_bayes
    prior_machine: str = ""                    # gp: the description whose in-process J is the prior mean
    log: object = field(default=sys.stderr)


class LiveTuner(Node):
    """The tuner's ROS side: target recorder, parameter and reset clients, and its lever (LeverSource)."""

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
        self.t0_stamp = 0.0
        self.limit = math.inf if settings.vibration_limit is None else settings.vibration_limit
        # the dead-man: what the operator holds (or, on the simulator, the tuner itself)
        self.enable_held, self.t_enable = False, -math.inf
        self.create_subscription(Bool, TUNING_ENABLE.pattern, self.on_enable, SENSOR_QOS)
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
                self.create_subscription(Imu, IMU.name(accelerometer=accs[0].name),
                                         lambda m: self.on_sample("accelerometer", m.header.stamp, m.linear_acceleration.y),
                                         SENSOR_QOS)
            else:
                side = "raise" if target == "p_raise" else "lower"
                self.create_subscription(FluidPressure, (PRESSURE_RAISE if side == "raise" else PRESSURE_LOWER).name(section=sec),
                                         lambda m, tg=target: self.on_sample(tg, m.header.stamp, m.fluid_pressure / 1e5),
                                         SENSOR_QOS)
        ctl = settings.controller.rstrip("/")
        self.set_client = self.create_client(SetParameters, f"{ctl}/set_parameters")
        self.get_client = self.create_client(GetParameters, f"{ctl}/get_parameters")
        self.reset_client = self.create_client(Trigger, SIM_RESET)
        self.lever = LeverSource(self, self.names, self.now, self.enabled, self.aborted, settings.sim_time,
                                 settings.hold_enable, settings.log)
        self.lever.start()

    # -- ROS callbacks (executor thread) ----------------------------------------------------------
    def on_enable(self, msg: Bool) -> None:
        self.enable_held, self.t_enable = bool(msg.data), time.monotonic()

    def enabled(self) -> bool:
        """The dead-man held, and said so within the controller's timeout."""
        return self.enable_held and time.monotonic() - self.t_enable <= 0.3

    def now(self) -> float:
        """The episode's clock, s: the simulator's /clock with ``sim_time``, else the wall's."""
        return self.get_clock().now().nanoseconds * 1e-9 if self.cfg.sim_time else time.monotonic()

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

    def close(self) -> None:
        """Stop the lever thread (before the node is destroyed)."""
        self.lever.close()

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
        while self.lever.pub.get_subscription_count() == 0:
            self.lever.check()
            if time.monotonic() > end:
                raise TuningError(f"nobody subscribes to {TUNER_JOY.pattern} after {self.cfg.timeout:g} s: is the "
                                  "controller running with commissioning:=true?")
            time.sleep(0.05)
        self.t0_stamp = self.get_clock().now().nanoseconds * 1e-9
        with self.lock:
            self.samples = {t: [] for t in self.targets}
        self.recording = True
        try:
            while not all(self.samples[t] for t in self.targets):
                self.lever.check()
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
            self.lever.check()
            if time.monotonic() > end:
                raise TuningError(f"the enable ({TUNING_ENABLE.pattern}) was not held within {self.cfg.enable_wait_s:g} s")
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
        self.lever.play(ep.profile)
        self.recording = True
        end = self.now() + ep.profile.duration + LEVER_PERIOD_S
        while self.now() < end and not self.aborted.is_set():
            self.lever.check()
            if not self.enabled():
                released = True
                break
            time.sleep(0.01)
        self.recording = False
        self.lever.halt()
        with self.lock:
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
