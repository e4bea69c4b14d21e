"""ROS 2 node around the damping controller: operator lever + sensors in, valve current out.

It steps once per complete pressure sample (the raise and lower workport pressures of every section
with one stamp), so the valve command follows the sample it was computed from as closely as the
executor allows; a watchdog at ``watchdog_hz`` keeps publishing (pass-through of the operator
command, with the reason on /diagnostics) when the pressures stop coming. Gains are the schedule's
unless set live: ``gains.<section>.<raise|lower>.<P|I|D>`` (all NaN = from the schedule; once
one of a set is given the set replaces the table, its other gains 0);
``mode`` switches between ``damping`` and ``open_loop`` at run time.
"""
from __future__ import annotations

import dataclasses
import math
import time
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_msgs.msg import Bool, Float64, Float64MultiArray

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.ros_runtime import (
    SENSOR_PUB_QOS,
    SENSOR_QOS,
    declare_table,
    describe,
    monotonic_or_sim_clock,
    spin_node,
)
from hydrodamp_common.topics import (
    ESTIMATOR_IMU,
    ESTIMATOR_JOINT_STATES,
    ESTIMATOR_LOAD,
    IMU,
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SUPPLY_PRESSURE,
    TUNER_JOY,
    TUNING_ENABLE,
    VALVE_COMMAND,
    VALVE_FEEDBACK,
)

from .controller import DampingController, InputLimits
from .gain_schedule import GAIN_NAMES, TABLES, load_schedule
from .rest_watch import LIMITS as REST_WATCH_LIMITS
from .rest_watch import RestWatchConfig
from .supervisor import SLEW_RATE_MIN, Mode, SupervisorConfig, input_fault, stamp_fault

MODES = ("damping", "open_loop")
RECOVERY_MIN_S = 0.05     # s: the floor of recovery_hold_s and recovery_ramp_s on the machine
LEVEL = {Mode.DAMPING: DiagnosticStatus.OK, Mode.OPEN_LOOP: DiagnosticStatus.OK,
         Mode.RECOVERING: DiagnosticStatus.WARN, Mode.FALLBACK: DiagnosticStatus.ERROR}


FIGURES = str.maketrans("", "", "0123456789.+-")   # deleted from a reason to compare it with the last one
ANGLE_PARSE_S = 0.02     # s: how old the scheduling angle may be at most
# what the controller reads once: changing them under a running supervisor would change what a
# timeout or a sample means mid-way (use_sim_time is refused by the runner for every node)
STARTUP_ONLY = ("machine", "schedule", "sample_rate_hz", "input_timeout_s", "command_timeout_s", "load_timeout_s",
                "angle_timeout_s", "watchdog_hz", "accelerometer", "allow_flagged_gains", "stamp_skew_s")


PARAMETERS = (
    ("machine", "crane", describe("machine description (section names and order)")),
    ("schedule", "gain_schedule_crane", describe("gain-schedule YAML: a name in config/ or a path")),
    ("mode", "damping", describe("'damping': operator command + correction; 'open_loop': pass-through")),
    ("sample_rate_hz", 500.0, describe("rate of the pressure samples (the controller's period)", 10.0, 5000.0)),
    ("input_timeout_s", 0.05, describe("an input older than this is stale: the section falls back", 0.005, 5.0)),
    ("angle_timeout_s", 0.2, describe("the estimator's joint angle older than this is stale (schedules over "
     "angle_deg, the boom angle compensator)", 0.005, 10.0)),
    ("load_timeout_s", 0.5, describe("the estimator's load mass older than this is stale (schedules over M_L)",
     0.01, 60.0)),
    ("command_timeout_s", 0.2, describe("no operator Joy for this long: the command is neutral (0)", 0.01, 10.0)),
    ("stamp_skew_s", 0.05, describe("a pressure sample or Joy stamped further than this ahead of the node's clock is "
     "refused (a clock ahead, a replayed future); one older than its timeout or before the last is refused too",
     0.001, 1.0)),
    ("watchdog_hz", 100.0, describe("publish rate while no pressure sample arrives (pass-through)", 1.0, 1000.0)),
    ("authority", 0.3, describe("largest |correction| added to the operator command", 0.0, 1.0)),
    ("slew_rate", 20.0, describe("largest change of the correction, 1/s (floor: a slew rate near zero would "
     "freeze a correction where it is, the valve open with the lever at rest)", SLEW_RATE_MIN, 1e6)),
    ("recovery_hold_s", 0.5, describe("inputs healthy this long before damping resumes (floor: one flicker of "
     "health must not bring damping back)", RECOVERY_MIN_S, 60.0)),
    ("recovery_ramp_s", 0.5, describe("the correction ramps back in over this time (floor: no full-strength "
     "correction on the first healthy sample)", RECOVERY_MIN_S, 60.0)),
    *((f"rest_watch.{k}", math.nan, describe(f"{text} (NaN = the schedule's rest_watch, else {getattr(RestWatchConfig, k):g}; "
       f"{REST_WATCH_LIMITS[k][0]:g}..{REST_WATCH_LIMITS[k][1]:g})")) for k, text in (
        ("travel_deg", "with the lever at rest the boom may move this far from where the lever returned to zero, deg; "
         "beyond it the correction is withdrawn until the lever moves"),
        ("creep_deg", "from rest_watch.settle_s after the stop the boom may creep this far (low-passed angle), deg; beyond "
         "it the correction is withdrawn until the lever moves"),
        ("settle_s", "after the lever returns to zero the stop has rung out and the creep bound applies, s (without a "
         "joint angle, the correction at rest ends here)"),
        ("withdraw_s", "the withdrawn correction ramps to zero over this time, s"),
        ("hold_deg", "with the lever at rest, once the boom is this far from where the lever returned to zero a "
         "correction may only bring it back, deg"))),
    ("accelerometer", "", describe("IMU name for acceleration feedback; empty = the machine's first")),
    ("allow_flagged_gains", False, describe("load a schedule with points the tuner's stability check flagged")),
    ("commissioning", False, describe("commissioning mode, read at start-up only: live gains (gains.*) are "
     "accepted inside the schedule's recorded gain bounds and act, with the tuner's lever, only while the "
     "tuning enable (a dead-man) is held; released, the operator's lever passes through. Off: live gains "
     "are refused", read_only=True)),
    ("authority_ceiling", math.nan, describe("the largest authority a live change may set; NaN = the start "
     "value of authority", read_only=True)),
    ("slew_rate_ceiling", math.nan, describe("the largest slew_rate a live change may set, 1/s; NaN = the "
     "start value of slew_rate", read_only=True)),
    ("tuner_lever_topic", TUNER_JOY.pattern, describe("commissioning: the live tuner's lever (Joy), taken "
     "instead of the operator's only while the enable is held", read_only=True)),
    ("enable_topic", TUNING_ENABLE.pattern, describe("commissioning: the dead-man (std_msgs/Bool, True "
     "while held: the operator's button, over CAN on a machine)", read_only=True)),
    ("enable_timeout_s", 0.3, describe("commissioning: an enable older than this counts as released",
     0.01, 10.0, read_only=True)),
)


class ControllerNode(Node):
    NODE_NAME = "hydrodamp_controller"
    PARAMETERS = PARAMETERS
    PARAMETER_PATTERNS = (r"gains\.\w+\.(raise|lower|rest_after_raise|rest_after_lower)\.[PID]",)
    HELP_NOTE = ("\n  gains.<section>.<raise|lower|rest_after_raise|rest_after_lower>.<P|I|D> (default nan)\n"
                 "      live gains of one of the section's tables (the rest tables if the schedule has them); "
                 "NaN = from the schedule")

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        self.now = monotonic_or_sim_clock(self)   # ages in simulated time on a lockstep graph
        self.sim_time = self.get_parameter("use_sim_time").value
        self._configure()
        self._clear_inputs()
        self._subscribe()
        gp = self.get_parameter
        self.pub_cmd = self.create_publisher(Float64MultiArray, VALVE_COMMAND.pattern, SENSOR_PUB_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.msg_cmd = Float64MultiArray()
        self.create_timer(1.0 / gp("watchdog_hz").value, self.watchdog)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"damping controller for {self.machine.name} ({', '.join(self.names)}), "
                               f"feedback={self.schedule.feedback}, mode={gp('mode').value}")

    def _configure(self) -> None:
        """The machine, the schedule and the controller from the start-up parameters; the live
        gain parameters of the schedule's tables; the ceilings and the commissioning state."""
        gp = self.get_parameter
        if gp("mode").value not in MODES:
            raise ConfigError("mode", gp("mode").value, f"must be one of {', '.join(MODES)}")
        self.machine = load_machine(resolve_config(gp("machine").value))
        self.names = self.machine.section_names
        self.schedule = load_schedule(resolve_config(gp("schedule").value), self.names, gp("allow_flagged_gains").value)
        self.dt = 1.0 / gp("sample_rate_hz").value
        self.timeout = gp("input_timeout_s").value
        self.command_timeout = gp("command_timeout_s").value
        pr = self.machine.sensors.pressure
        limits = InputLimits(timeout_s=self.timeout, load_timeout_s=gp("load_timeout_s").value,
                             angle_timeout_s=gp("angle_timeout_s").value,
                             pressure_min=pr.range_min - 1e5, pressure_max=pr.range_max)
        sup = SupervisorConfig(**{k: gp(k).value for k in ("authority", "slew_rate", "recovery_hold_s", "recovery_ramp_s")})
        self.ctl = DampingController.for_machine(self.machine, self.dt, self.schedule, sup, limits,
                                                 rest_watch=self._rest_watch_config({}))
        # one set per table the schedule has: raise, lower and, if tuned, the rest tables of the stop
        self.tables = {s: [t for t in TABLES if t in self.schedule.tables[s]] for s in self.names}
        for s in self.names:
            for d in self.tables[s]:
                for g in GAIN_NAMES:
                    self.declare_parameter(f"gains.{s}.{d}.{g}", math.nan, describe(f"{g}* of {s}'s {d} table; NaN = from the schedule"))
        self.commissioning = gp("commissioning").value
        self.ceiling = {name: (gp(name).value if math.isnan(gp(f"{name}_ceiling").value) else gp(f"{name}_ceiling").value)
                        for name in ("authority", "slew_rate")}
        for name, cap in self.ceiling.items():
            if gp(name).value > cap:
                raise ConfigError(name, gp(name).value, f"above its ceiling {name}_ceiling ({cap:g})")
        self.gain_bounds = {g: tuple(b) for g, b in ((self.schedule.tuning or {}).get("gain_bounds") or {}).items()}
        self.live_log: deque[str] = deque(maxlen=5)     # the last live changes, accepted or refused
        self.enabled = False                            # commissioning: the dead-man held (and fresh)
        self.t_enable, self.enable_value = -math.inf, False
        self.tuner_command, self.t_tuner = np.zeros(len(self.names)), -math.inf
        if not self.commissioning:
            self._apply_overrides({})      # gains given at start-up (-p gains...:=) are configuration, not a live change
        self.open_loop = gp("mode").value == "open_loop"
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.add_post_set_parameters_callback(self.after_set_parameters)

    def _clear_inputs(self) -> None:
        """No input yet: every latest value unknown and infinitely old, the stamp checks' history empty."""
        gp = self.get_parameter
        n = len(self.names)
        self.command = np.zeros(n)
        self.t_command = -math.inf
        self.p_raise, self.p_lower = np.full(n, math.nan), np.full(n, math.nan)
        self.t_pressure = -math.inf
        self.stroke, self.t_estimate, self.estimate_valid = np.full(n, math.nan), -math.inf, False
        self.angles = np.full(n, math.nan)
        self.sensed_angles, self.t_sensed = None, -math.inf      # the machine's angle sensors, where it has them
        self.load_mass, self.t_load = 0.0, -math.inf
        self.accel, self.t_accel = math.nan, -math.inf
        self.counts = {"samples": 0, "watchdog_steps": 0, "stamps_refused": 0}
        ros_clock = self.get_clock()
        self.clock_s = lambda: ros_clock.now().nanoseconds * 1e-9     # the sensors' stamps are on this clock
        self.stamp_skew = gp("stamp_skew_s").value
        self.stamp_fault, self.last_stamp = None, -math.inf
        # per topic too: a topic whose stamps go back never completes a sample with its partners,
        # so the complete samples alone would not show it (one DDS writer delivers in order)
        self.topic_stamp, self.topic_fault = {}, None
        self.last_joy_stamp = self.last_tuner_stamp = -math.inf
        self.last_stamp_refusal = ""
        self.p_supply, self.t_supply = math.nan, -math.inf
        # the valve drivers' measured currents (a CAN bridge with driver feedback): once the topic
        # has been seen, a NaN entry or a silent topic is a fault of that section's valve
        self.valve_feedback, self.t_valve_feedback = None, -math.inf
        # sample stamp -> command published, s (the plant stamps with the same machine clock)
        self.latency: deque[float] = deque(maxlen=30000)
        self.pending: dict[tuple[int, int], dict[int, float]] = {}
        self.last_modes = None

    def _subscribe(self) -> None:
        """The inputs this schedule and this machine need, and no more."""
        gp = self.get_parameter
        n = len(self.names)
        # shallow queues: a controller that fell behind must act on the newest sample, not work
        # through a backlog (with depth 200 the command lagged its sample by 0.2-2 s under load)
        fresh = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
        self.topics = [t.name(section=s) for t in (PRESSURE_RAISE, PRESSURE_LOWER) for s in self.names]
        for i, t in enumerate(self.topics):
            self.create_subscription(FluidPressure, t, lambda m, i=i: self.on_pressure(i, m), fresh)
        self.create_subscription(Joy, OPERATOR_JOY.pattern, self.on_joy, SENSOR_QOS)
        # the supply pressure, where the machine has the sensor: its plausibility against the workports
        # and the pump running at all (sensor_plausibility)
        self.create_subscription(FluidPressure, SUPPLY_PRESSURE.pattern, self.on_supply, fresh)
        self.create_subscription(Float64MultiArray, VALVE_FEEDBACK.pattern, self.on_valve_feedback, fresh)
        if self.commissioning:
            self.enable_timeout = gp("enable_timeout_s").value
            self.create_subscription(Joy, gp("tuner_lever_topic").value, self.on_tuner_joy, SENSOR_QOS)
            self.create_subscription(Bool, gp("enable_topic").value, self.on_enable, SENSOR_QOS)
        # only what the schedule needs: every 500 Hz subscription costs ~10 % of a core in rclpy
        fb = self.schedule.feedback
        if fb == "rod":
            self.create_subscription(JointState, ESTIMATOR_JOINT_STATES.pattern, self.on_estimate, SENSOR_QOS)
        else:
            # the angle at which a lever leaves zero (a schedule over angle_deg) and the rest watch's
            # (rest_watch): keep the raw message and convert it at most every ANGLE_PARSE_S (the
            # conversion at 500 Hz costs ~10 % of a core, which a loaded 2-core machine pays in stale
            # pressure samples)
            self._raw_estimate, self._t_parsed = None, -math.inf
            self.create_subscription(JointState, ESTIMATOR_JOINT_STATES.pattern, self.on_estimate_raw,
                                     SENSOR_QOS, raw=True)
        if any(getattr(self.machine.sensors, a, None) is not None for a in ("boom_angle", "angles")):
            # the watch at rest prefers the machine's angle sensors to the estimator's angle (raw, as above)
            self.sensed_angles = np.full(n, math.nan)
            self.create_subscription(JointState, JOINT_STATES.pattern, self.on_sensed_raw, SENSOR_QOS, raw=True)
        if self.ctl.needs_load:
            self.create_subscription(Float64, ESTIMATOR_LOAD.pattern, self.on_load, SENSOR_QOS)
        accs = [a.name for a in self.machine.sensors.accelerometers]
        acc = gp("accelerometer").value or (accs[0] if accs else "")
        if fb == "rod" and acc:
            # the estimator marks its estimate invalid by the covariance of its tip IMU
            self.create_subscription(Imu, ESTIMATOR_IMU.name(accelerometer=acc), self.on_estimator_imu, SENSOR_QOS)
        if fb == "acceleration":
            if not acc:
                raise ConfigError("accelerometer", acc, "acceleration feedback needs an accelerometer in the machine description")
            cfg = next((a for a in self.machine.sensors.accelerometers if a.name == acc), None)
            # the second reading: across the boom on the crane (Imu y), vertical on the loader (Imu z)
            self.accel_axis = cfg.message_axes[1] if cfg is not None else "y"
            self.create_subscription(Imu, IMU.name(accelerometer=acc), self.on_imu, SENSOR_QOS)

    # -- parameters --------------------------------------------------------------------------
    def _apply_overrides(self, changed: dict) -> None:
        for s in self.names:
            for d in self.tables[s]:
                vals = [changed.get(f"gains.{s}.{d}.{g}", self.get_parameter(f"gains.{s}.{d}.{g}").value)
                        for g in GAIN_NAMES]
                if all(math.isnan(v) for v in vals):
                    self.ctl.set_override(s, d, None)
                else:   # once one gain of a set is given, the set replaces the table; a gain not given is 0
                    self.ctl.set_override(s, d, [0.0 if math.isnan(v) else v for v in vals])

    def _refuse(self, text: str) -> SetParametersResult:
        self._log_change(f"refused: {text}")
        return SetParametersResult(successful=False, reason=text)

    def _log_change(self, text: str) -> None:
        """Every live change, accepted or refused, goes to /diagnostics at once."""
        self.live_log.append(text)
        self.get_logger().info(f"live parameter change {text}")
        self.publish_diagnostics()

    def _check_gain(self, name: str, value: float) -> str | None:
        """Why a live gain cannot be taken (None if it can)."""
        if not self.commissioning:
            return (f"{name}: live gains need commissioning:=true at start-up (a node on the machine's network "
                    "must not retune the controller)")
        if math.isinf(value):
            return f"{name}: must be finite (NaN = the schedule's)"
        gain = name.rsplit(".", 1)[1]
        # NaN hands the gain back to the schedule; 0 switches an untuned gain off, as the tuner sends
        # the gains its plan leaves out
        if math.isnan(value) or (value == 0.0 and gain not in self.gain_bounds):
            return None
        if gain not in self.gain_bounds:
            return (f"{name}: {value:g}: the schedule records no tuning bounds for {gain}* "
                    f"(its tuning.gain_bounds: {sorted(self.gain_bounds) or 'none'})")
        lo, hi = self.gain_bounds[gain]
        if not lo <= value <= hi:
            return f"{name}: {value:g} outside the tuning plan's bounds [{lo:g}, {hi:g}]"
        return None

    def on_set_parameters(self, params) -> SetParametersResult:
        """Validates the whole set and changes nothing (rclpy calls it once for an atomic set, once
        per name otherwise): a refused name refuses the set, so an atomic set is all or nothing.
        :meth:`after_set_parameters` applies what was accepted."""
        for prm in params:
            why = self._check_change(prm.name, prm.value)
            if why:
                return self._refuse(why)
        return SetParametersResult(successful=True)

    def _check_change(self, name: str, value) -> str | None:
        """Why a live change of ``name`` to ``value`` cannot be taken (None if it can). The
        descriptors' ranges (the floors and ceilings of the table) are rclpy's check, before this."""
        if name == "mode":
            return None if value in MODES else f"mode must be one of {', '.join(MODES)}"
        if name.startswith("gains."):
            return self._check_gain(name, float(value))
        if name in ("authority", "slew_rate"):
            v = float(value)
            if not math.isfinite(v):
                return f"{name} must be finite"
            if v > self.ceiling[name]:
                return f"{name} {v:g} above its ceiling {self.ceiling[name]:g} (fixed at start-up)"
            return None
        if name in ("recovery_hold_s", "recovery_ramp_s"):
            return None if math.isfinite(float(value)) else f"{name} must be finite"
        if name.startswith("rest_watch."):
            try:
                self._rest_watch_config({name: value})
            except ValueError as e:
                return str(e)
            return None
        if name in STARTUP_ONLY:
            return f"{name} is read at start-up only"
        return None

    def _rest_watch_config(self, changes: dict) -> RestWatchConfig:
        """The rest watch's bounds: the schedule's (or the defaults), each parameter that is not NaN
        instead, with ``changes`` (name -> value) applied; ValueError if a bound lies outside its
        floor and ceiling (rest_watch.LIMITS)."""
        cfg = self.schedule.rest_watch or RestWatchConfig()
        values = {}
        for k in REST_WATCH_LIMITS:
            v = float(changes.get(f"rest_watch.{k}", self.get_parameter(f"rest_watch.{k}").value))
            if not math.isnan(v):
                values[k] = v
        return dataclasses.replace(cfg, **values)

    def after_set_parameters(self, params) -> None:
        """Applies a set that :meth:`on_set_parameters` accepted as a whole."""
        changed, accepted, watch_changes = {}, [], {}
        for prm in params:
            if prm.name == "mode":
                self.open_loop = prm.value == "open_loop"
                accepted.append(f"mode = {prm.value}")
            elif prm.name.startswith("gains."):
                changed[prm.name] = float(prm.value)
                accepted.append(f"{prm.name} = {float(prm.value):g}")
            elif prm.name in ("authority", "slew_rate", "recovery_hold_s", "recovery_ramp_s"):
                for sup in self.ctl.supervisors:
                    setattr(sup.cfg, prm.name, float(prm.value))
                accepted.append(f"{prm.name} = {float(prm.value):g}")
            elif prm.name.startswith("rest_watch."):
                watch_changes[prm.name] = float(prm.value)
                accepted.append(f"{prm.name} = {float(prm.value):g}")
        if watch_changes:
            self.ctl.set_rest_watch(self._rest_watch_config(watch_changes))
        if changed and self.enabled:
            self._apply_overrides(changed)
        if accepted:
            self._log_change("accepted: " + ", ".join(accepted))

    def on_tuner_joy(self, msg: Joy) -> None:
        t, self.last_tuner_stamp = self._lever_time(msg, self.last_tuner_stamp)
        if t is None:
            return
        ax = list(msg.axes)[:len(self.names)]
        self.tuner_command[:] = ax + [0.0] * (len(self.names) - len(ax))
        self.t_tuner = t

    def on_enable(self, msg: Bool) -> None:
        self.enable_value, self.t_enable = bool(msg.data), self.now()

    def _update_enable(self, now: float) -> None:
        """Commissioning: the tuner's gains act while the dead-man is held, and only then."""
        enabled = self.enable_value and now - self.t_enable <= self.enable_timeout
        if enabled != self.enabled:
            self.enabled = enabled
            if enabled:
                self._apply_overrides({})          # the live gains set so far take effect
            else:
                for s in self.names:               # withdrawn: the lever passes through
                    for d in self.tables[s]:
                        self.ctl.set_override(s, d, None)
            self._log_change("tuning enable " + ("held: the tuner's lever and gains act" if enabled
                                                 else "released: the tuner's gains withdrawn, the operator's lever passes through"))

    # -- inputs ------------------------------------------------------------------------------
    def on_supply(self, msg: FluidPressure) -> None:
        self.p_supply, self.t_supply = msg.fluid_pressure, self.now()

    def on_valve_feedback(self, msg: Float64MultiArray) -> None:
        self.valve_feedback, self.t_valve_feedback = list(msg.data), self.now()

    def _driver_faults(self, now: float) -> list[str | None] | None:
        """Per section, why its valve driver cannot be trusted: its entry of /hydrodamp/valve/feedback
        NaN (the bridge found it missing, faulty or not following), or the topic silent."""
        fb = self.valve_feedback
        if fb is None:
            return None          # no driver feedback on this machine (a simulator, a bridge without it)
        n = len(self.names)
        if now - self.t_valve_feedback > self.timeout:
            return [f"valve driver feedback silent for {(now - self.t_valve_feedback) * 1e3:.0f} ms"] * n
        if len(fb) != n:
            return [f"valve driver feedback has {len(fb)} entries for {n} sections"] * n
        return [None if math.isfinite(v) else "valve driver: feedback missing, faulty or not following (see the bridge's "
                "diagnostics)" for v in fb]

    def _lever_time(self, msg: Joy, last: float) -> tuple[float | None, float]:
        """When a lever was issued, on the node's own clock (``self.now``), and the newest stamp so far;
        None when its stamp is bad (the last good lever ages into neutral). A stamped lever counts
        from its stamp, so one that waited in a queue is never held longer than
        ``command_timeout_s`` after it was issued; an unstamped Joy (0: a CLI publisher) counts from
        its arrival."""
        st = msg.header.stamp
        now = self.now()
        if st.sec == 0 and st.nanosec == 0:
            return now, last
        stamp, clock = st.sec + 1e-9 * st.nanosec, self.clock_s()
        why = stamp_fault("lever (Joy)", stamp, clock, last, self.command_timeout, self.stamp_skew)
        if why:
            self.counts["stamps_refused"] += 1
            self.last_stamp_refusal = why
            return None, last
        return now - max(clock - stamp, 0.0), stamp

    def on_joy(self, msg: Joy) -> None:
        t, self.last_joy_stamp = self._lever_time(msg, self.last_joy_stamp)
        if t is None:
            return
        ax = list(msg.axes)[:len(self.names)]
        self.command[:] = ax + [0.0] * (len(self.names) - len(ax))
        self.t_command = t

    def on_estimate(self, msg: JointState) -> None:
        n = len(self.names)
        if len(msg.position) >= 2 * n:        # the strokes, then the joint angles (docs/topics.md)
            self.stroke[:] = msg.position[:n]
            self.angles[:] = msg.position[n:2 * n]
            self.t_estimate = self.now()

    def on_estimate_raw(self, data: bytes) -> None:
        now = self.now()
        self._raw_estimate = data
        if now - self._t_parsed >= ANGLE_PARSE_S:
            self._parse_estimate(now)
        self.t_estimate = now           # the estimator is alive; the angle held is <= ANGLE_PARSE_S old

    def on_sensed_raw(self, data: bytes) -> None:
        """The angle sensors' reading, converted at most every ANGLE_PARSE_S (the watch needs no more)."""
        now = self.now()
        if now - self.t_sensed >= ANGLE_PARSE_S:
            pos = list(deserialize_message(data, JointState).position)[:len(self.names)]
            if len(pos) == len(self.names):
                self.sensed_angles[:] = pos
                self.t_sensed = now

    def _parse_estimate(self, now: float) -> None:
        if self._raw_estimate is not None:
            self.on_estimate(deserialize_message(self._raw_estimate, JointState))
            self._raw_estimate, self._t_parsed = None, now

    def on_estimator_imu(self, msg: Imu) -> None:
        self.estimate_valid = msg.linear_acceleration_covariance[0] >= 0.0

    def on_load(self, msg: Float64) -> None:
        self.load_mass, self.t_load = msg.data, self.now()

    def on_imu(self, msg: Imu) -> None:
        self.accel, self.t_accel = getattr(msg.linear_acceleration, self.accel_axis), self.now()

    def on_pressure(self, i: int, msg: FluidPressure) -> None:
        key = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        last, self.topic_stamp[i] = self.topic_stamp.get(i), key     # one jump back is one fault
        if last is not None and key < last:
            self.topic_fault = (f"{self.topics[i]}: stamp jumped back "
                                f"{(last[0] - key[0]) * 1e3 + (last[1] - key[1]) * 1e-6:.1f} ms")
            self.counts["stamps_refused"] += 1
            return
        sample = self.pending.setdefault(key, {})
        sample[i] = msg.fluid_pressure
        if len(sample) < len(self.topics):
            if len(self.pending) > 20:   # incomplete samples that will never complete
                for k in sorted(self.pending)[:-10]:
                    del self.pending[k]
            return
        del self.pending[key]
        for k in [k for k in self.pending if k < key]:
            del self.pending[k]           # older and still incomplete: superseded
        n = len(self.names)
        self.p_raise[:] = [sample[j] for j in range(n)]
        self.p_lower[:] = [sample[n + j] for j in range(n)]
        self.t_pressure = self.now()
        self.counts["samples"] += 1
        stamp = key[0] + 1e-9 * key[1]
        self.stamp_fault = self.topic_fault or stamp_fault("pressure sample", stamp, self.clock_s(), self.last_stamp,
                                                           self.timeout, self.stamp_skew)
        self.topic_fault = None
        if self.stamp_fault:
            self.counts["stamps_refused"] += 1
        self.last_stamp = stamp       # a jump back is one fault, not a fallback until the clock catches up
        self.step(key)

    # -- control -----------------------------------------------------------------------------
    def step(self, key=None) -> None:
        now = self.now()
        open_loop = self.open_loop
        if self.commissioning:
            self._update_enable(now)
            if self.enabled:
                # one lever source at a time: the tuner's, while the operator holds the enable
                fresh = now - self.t_tuner <= self.command_timeout
                command = self.tuner_command if fresh else np.zeros(len(self.names))
            else:
                open_loop = True
                command = self.command if now - self.t_command <= self.command_timeout else np.zeros(len(self.names))
        else:
            command = self.command if now - self.t_command <= self.command_timeout else np.zeros(len(self.names))
        if self.ctl.needs_angle and self.schedule.feedback != "rod" and self.ctl.leaves_zero(command):
            self._parse_estimate(now)         # a lever leaves zero: the schedule latches the newest angle
        age = np.full(len(self.names), now - self.t_pressure)
        p_supply, sample_fault = None, self.stamp_fault
        if self.t_supply > -math.inf:          # the machine has the sensor: a stale, NaN or out-of-range one is a fault
            lim = self.ctl.limits
            why = input_fault("supply pressure", self.p_supply, now - self.t_supply, self.timeout,
                              lim.pressure_min, lim.pressure_max)
            if why is None:
                p_supply = self.p_supply
            else:
                sample_fault = sample_fault or why
        out = self.ctl.step(command, self.p_raise, self.p_lower, age, self.load_mass, now - self.t_load,
                            self.stroke, now - self.t_estimate, self.estimate_valid,
                            self.accel, now - self.t_accel, open_loop, self.angles, p_supply, sample_fault,
                            self._driver_faults(now), self.sensed_angles, now - self.t_sensed)
        self.msg_cmd.data = out.tolist()
        self.pub_cmd.publish(self.msg_cmd)
        if key is not None and not self.sim_time:      # on /clock the stamps are simulated: no latency
            self.latency.append(time.time() - (key[0] + 1e-9 * key[1]))
        # a change of mode, or of the reason (without the figures in it, which change every sample), is
        # reported at once, not at the next second: a new fault during a fallback is news too
        modes = [(s.mode, s.withdrawn is not None, (s.reason or "").translate(FIGURES)) for s in self.ctl.status]
        if modes != self.last_modes:
            self.last_modes = modes
            self.publish_diagnostics()

    def watchdog(self) -> None:
        if self.now() - self.t_pressure > 2 * self.dt + 0.005:
            self.counts["watchdog_steps"] += 1
            self.step()

    def publish_diagnostics(self) -> None:
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        lat_vals = {}
        if self.latency:
            lat = np.array(self.latency)
            p50, p99 = np.percentile(lat, [50, 99])
            lat_vals = {"latency_p50_ms": f"{p50 * 1e3:.3f}", "latency_p99_ms": f"{p99 * 1e3:.3f}",
                        "latency_max_ms": f"{lat.max() * 1e3:.3f}", "latency_n": str(len(lat))}
        for name, st, sup in zip(self.names, self.ctl.status, self.ctl.supervisors):
            ds = DiagnosticStatus(name=f"hydrodamp_controller: {name}", hardware_id=self.machine.name)
            ds.level = LEVEL[st.mode]
            ds.message = st.reason if st.in_table else f"{st.reason}; operating point outside the gain table (clamped)"
            if (not st.in_table or st.withdrawn) and ds.level == DiagnosticStatus.OK:
                ds.level = DiagnosticStatus.WARN
            vals = {"mode": st.mode.value, "table": st.table, "P": f"{st.gains[0]:.6g}", "I": f"{st.gains[1]:.6g}", "D": f"{st.gains[2]:.6g}",
                    "in_table": str(st.in_table).lower(), "correction": f"{st.correction:.4f}", "faults": str(sup.faults),
                    "feedback": self.schedule.feedback, "rest_watch": st.withdrawn or "watching"}
            vals.update({k: str(v) for k, v in self.counts.items()})
            vals.update(lat_vals)
            vals["commissioning"] = str(self.commissioning).lower()
            if self.commissioning:
                vals["tuning_enabled"] = str(self.enabled).lower()
                vals["lever_source"] = "tuner" if self.enabled else "operator (passes through)"
            vals["authority"] = f"{self.ctl.supervisors[0].cfg.authority:g}"
            vals["authority_ceiling"] = f"{self.ceiling['authority']:g}"
            if self.live_log:
                vals["last_live_change"] = self.live_log[-1]
            if self.last_stamp_refusal:
                vals["last_lever_stamp_refused"] = self.last_stamp_refusal
            ds.values = [KeyValue(key=k, value=v) for k, v in vals.items()]
            arr.status.append(ds)
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return spin_node(ControllerNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
