"""ROS 2 node: a real machine's CAN bus as the suite's topic contract, and valve commands back.

Frames are read on their own thread (``bus.recv``, not one frame per timer tick), decoded by
:class:`FrameDecoder` and published at once, stamped with the frame's receive time. The valve
frames go out on a second thread at the drivers' frame period: the last /hydrodamp/valve/command,
or zero current (the valve's safe state) when it is older than ``valve_command_timeout_s`` or the
bus has failed; a failed bus is reopened every ``reopen_period_s``. Where the mapping gives the
drivers' feedback frames, /hydrodamp/valve/feedback carries each section's measured current (NaN for
a driver that is missing, reports a fault or does not follow: the controller's pass-through). ``replay_log`` plays a recorded
CAN log (candump .log, .asc, .blf, via python-can's LogReader and MessageSync) as if it were the bus.
"""
from __future__ import annotations

import math
import struct
import sys
import threading
import time

import can
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.exceptions import InvalidHandle
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_msgs.msg import Bool, Float64MultiArray

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.ros_runtime import (
    SENSOR_PUB_QOS,
    SENSOR_QOS,
    declare_table,
    describe,
    spin_node,
    stamp_of,
)
from hydrodamp_common.topics import VALVE_COMMAND, VALVE_FEEDBACK

from .can_mapping import load_mapping
from .driver_feedback import DriverFeedbackMonitor
from .frame_codec import FAULTS, FrameDecoder, ValveEncoder

RCLError = _rclpy.RCLError
# what python-can raises for a bus that fails or an interface that is not there (python-can's own
# CanError, the OS's socket errors, an unknown interface name or a driver it cannot import)
BUS_ERRORS = (can.CanError, OSError, ValueError, ImportError, NotImplementedError)

MSG_TYPES = {"FluidPressure": FluidPressure, "Joy": Joy, "Imu": Imu, "JointState": JointState, "Bool": Bool}


PARAMETERS = (
    ("machine", "crane", describe("machine description (section order of /hydrodamp/valve/command)")),
    ("mapping", "can_mapping_crane", describe("mapping YAML (which DBC signal feeds which topic): name in config/ or path")),
    ("interface", "socketcan", describe("python-can interface: socketcan, virtual, pcan, kvaser, ...")),
    ("channel", "can0", describe("python-can channel")),
    ("bitrate", 500000, describe("bus bitrate, bit/s", 10000, 1000000, integer=True)),
    ("replay_log", "", describe("play this CAN log (.log/.asc/.blf) as the bus instead of opening one")),
    ("replay_rate", 1.0, describe("replay speed: 1 = the log's own timing", 0.01, 100.0)),
    ("valve_current_max_ma", 3000.0, describe("coil current at |i_n| = 1 (seed 8.2: 0-3 A drivers)", 1.0, 10000.0)),
    ("valve_deadband", 0.02, describe("|i_n| below this sends 0 mA", 0.0, 0.5)),
    ("valve_command_timeout_s", 0.1, describe("a valve command older than this sends zero current", 0.005, 10.0)),
    ("reopen_period_s", 1.0, describe("retry period for a failed bus", 0.05, 60.0)),
)


class CanBridgeNode(Node):
    NODE_NAME = "hydrodamp_can_bridge"
    PARAMETERS = PARAMETERS

    def __init__(self, **node_kwargs) -> None:
        super().__init__(self.NODE_NAME, **node_kwargs)
        declare_table(self, PARAMETERS)
        gp = self.get_parameter
        self.machine = load_machine(resolve_config(gp("machine").value))
        self.mapping = load_mapping(resolve_config(gp("mapping").value))
        names = self.machine.section_names
        self.valve_index = []
        for i, v in enumerate(self.mapping.valves):
            if v.section not in names:
                raise ConfigError(f"valves[{i}].section", v.section, f"not a section of {self.machine.name} ({', '.join(names)})",
                                  self.mapping.source)
            self.valve_index.append(names.index(v.section))
        self.decoder = FrameDecoder(self.mapping)
        self.encoder = ValveEncoder(self.mapping, gp("valve_current_max_ma").value, gp("valve_deadband").value)
        self.bus_args = dict(interface=gp("interface").value, channel=gp("channel").value, bitrate=gp("bitrate").value)
        self.replay = gp("replay_log").value
        self.replay_rate = gp("replay_rate").value
        self.cmd_timeout = gp("valve_command_timeout_s").value
        self.reopen_period = gp("reopen_period_s").value

        self.pubs, self.msgs, self.topic_fields = {}, {}, {}
        for i, s in enumerate(self.mapping.sensors):
            self.topic_fields.setdefault(s.topic, []).append(i)
        for topic, typ in self.mapping.topics.items():
            self.pubs[topic] = self.create_publisher(MSG_TYPES[typ], topic, SENSOR_PUB_QOS)
            self.msgs[topic] = self._blank(typ, [self.mapping.sensors[i] for i in self.topic_fields[topic]])
        self.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern, self.on_command, SENSOR_QOS)
        # a replay drives no valves: nothing to check the drivers against
        self.feedback = DriverFeedbackMonitor(self.mapping, gp("valve_current_max_ma").value)
        self.check_drivers = self.feedback.enabled and not self.replay
        self.driver_faults: list[str] = []
        if self.check_drivers:
            self.pub_feedback = self.create_publisher(Float64MultiArray, VALVE_FEEDBACK.pattern, SENSOR_PUB_QOS)
            self.msg_feedback = Float64MultiArray(data=[math.nan] * len(names))
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)

        self.command = [0.0] * len(names)
        self.t_command = -math.inf
        self.counts = {"published": 0, "valve_frames": 0, "valve_zero_sends": 0, "bus_errors": 0, "reopens": 0}
        self.bus = None
        self.bus_state = "closed"
        self.bus_lock = threading.Lock()
        self.running = threading.Event()
        self.last_stale: list[str] = []
        self.replay_done = False
        self.reader = threading.Thread(target=self._read_loop, name="can_reader", daemon=True)
        self.writer = threading.Thread(target=self._write_loop, name="can_writer", daemon=True)
        self.create_timer(0.02, self.check_stale)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"CAN bridge: {self.mapping.dbc_path.name} via "
                               f"{'replay of ' + self.replay if self.replay else self.bus_args}")

    # -- lifecycle (spin_node calls these) --------------------------------------------------
    def start(self) -> None:
        # a frame waits for the GIL while the executor thread runs: hand it over every 0.2 ms, not 5 ms
        sys.setswitchinterval(2e-4)
        self.running.set()
        self.reader.start()
        self.writer.start()

    def stop(self) -> None:
        self.running.clear()
        for t in (self.reader, self.writer):
            if t.is_alive():
                t.join(timeout=2.0)
        self._close_bus()

    # -- bus ---------------------------------------------------------------------------------
    def _open_bus(self) -> bool:
        try:
            bus = can.Bus(**self.bus_args)
        except BUS_ERRORS as e:   # an interface that is not there or will not open: report, retry later
            self._bus_failed(f"cannot open {self.bus_args['interface']}:{self.bus_args['channel']}: {e}")
            return False
        with self.bus_lock:
            self.bus = bus
        if self.bus_state != "closed":
            self.counts["reopens"] += 1
        self.bus_state = "open"
        return True

    def _close_bus(self) -> None:
        with self.bus_lock:
            bus, self.bus = self.bus, None
        if bus is not None:
            try:
                bus.shutdown()
            except BUS_ERRORS:
                pass   # already broken

    def _bus_failed(self, why: str) -> None:
        self.counts["bus_errors"] += 1
        self.bus_state = f"failed: {why}"
        # the command from before the failure is not resumed: after the reopen the valves get zero
        # current until the controller sends a new one
        self.t_command = -math.inf
        self._close_bus()
        try:                      # at once, not at the next 1 Hz report
            self.publish_diagnostics()
        except (InvalidHandle, RCLError):
            pass   # the context is shutting down

    def _read_loop(self) -> None:
        if self.replay:
            self._replay_loop()
            return
        next_open = 0.0
        while self.running.is_set():
            bus = self.bus
            if bus is None:
                if time.monotonic() >= next_open:
                    next_open = time.monotonic() + self.reopen_period
                    if self._open_bus():
                        continue
                time.sleep(0.02)
                continue
            try:
                msg = bus.recv(timeout=0.1)
            except BUS_ERRORS as e:   # bus-off, vanished interface, driver error
                self._bus_failed(f"receive: {e}")
                next_open = time.monotonic() + self.reopen_period
                continue
            if msg is not None:
                self.on_frame(msg)

    def _replay_loop(self) -> None:
        try:
            reader = can.LogReader(self.replay)
        except (*BUS_ERRORS, struct.error) as e:
            self._bus_failed(f"cannot read log {self.replay}: {e}")
            return
        self.bus_state = f"replaying {self.replay}"
        rate = self.replay_rate

        def retimed():
            """Log time -> now (stamps like a live bus's), compressed or stretched by the rate."""
            t_log0 = t_now0 = None
            for msg in reader:
                if t_log0 is None:
                    t_log0, t_now0 = msg.timestamp, time.time()
                msg.timestamp = t_now0 + (msg.timestamp - t_log0) / rate
                yield msg
        for msg in can.MessageSync(retimed(), timestamps=True, skip=3600.0):
            if not self.running.is_set():
                break
            self.on_frame(msg)
        self.replay_done = True
        self.bus_state = f"replay of {self.replay} done"

    def _write_loop(self) -> None:
        if not self.mapping.valves:
            return
        period = min(v.period_s for v in self.mapping.valves)
        next_t = time.monotonic()
        while self.running.is_set():
            next_t += period
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                next_t = time.monotonic()
            fresh = time.monotonic() - self.t_command <= self.cmd_timeout and self.bus_state == "open"
            bus = self.bus
            if bus is None:
                continue
            for k, idx in enumerate(self.valve_index):
                i_n = self.command[idx] if fresh else 0.0
                self.feedback.sent(k, *self.encoder.coil_currents(k, i_n))
                fid, data = self.encoder.encode(k, i_n)
                try:
                    bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=fid > 0x7FF), timeout=0.01)
                    self.counts["valve_frames"] += 1
                    if not fresh:
                        self.counts["valve_zero_sends"] += 1
                except BUS_ERRORS as e:
                    self._bus_failed(f"send: {e}")
                    break

    # -- frames -> topics --------------------------------------------------------------------
    @staticmethod
    def _blank(typ: str, fields):
        m = MSG_TYPES[typ]()
        if typ == "Joy":
            m.axes = [0.0] * (max(f.index for f in fields) + 1)
        elif typ == "JointState":
            n = max(f.index for f in fields) + 1
            m.name = [""] * n
            for f in fields:
                m.name[f.index] = f.name
            m.position = [0.0] * n
        elif typ == "Imu":
            m.orientation_covariance[0] = -1.0       # no orientation from an accelerometer
        if typ != "Bool":                            # a button (the tuning enable) has no header
            m.header.frame_id = fields[0].topic.rsplit("/", 2)[-2] if typ == "Imu" else ""
        return m

    def on_frame(self, frame: can.Message) -> None:
        if self.feedback.decode(frame.arbitration_id, frame.data, frame.timestamp):
            return
        updated = self.decoder.decode(frame.arbitration_id, frame.data, frame.timestamp, frame.is_error_frame)
        if not updated:
            return
        sensors, dec = self.mapping.sensors, self.decoder
        for topic in dict.fromkeys(sensors[i].topic for i in updated):
            fields = self.topic_fields[topic]
            # a topic goes out only when every field of it is fresh: a stale sensor stops its topic
            if any(frame.timestamp - dec.stamps[i] > sensors[i].timeout_s for i in fields):
                continue
            m = self.msgs[topic]
            for i in fields:
                self._set(m, sensors[i], dec.values[i])
            if hasattr(m, "header"):
                m.header.stamp = stamp_of(frame.timestamp)
            self.pubs[topic].publish(m)
            self.counts["published"] += 1

    @staticmethod
    def _set(m, s, value: float) -> None:
        if s.type == "FluidPressure":
            m.fluid_pressure = value
        elif s.type == "Joy":
            m.axes[s.index] = value
        elif s.type == "JointState":
            m.position[s.index] = value
        elif s.type == "Bool":
            m.data = value >= 0.5                    # a button: pressed above half its range
        else:
            vec, axis = s.field.split(".")
            setattr(getattr(m, vec), axis, value)

    # -- commands, staleness, diagnostics ----------------------------------------------------
    def on_command(self, msg: Float64MultiArray) -> None:
        data = list(msg.data)
        if len(data) != len(self.command) or not all(math.isfinite(v) for v in data):
            return      # a malformed command is not used: the timeout sends zero current
        self.command = [min(max(v, -1.0), 1.0) for v in data]
        self.t_command = time.monotonic()

    def check_stale(self) -> None:
        now = time.time()
        sensors = self.mapping.sensors
        stale = sorted({f"{sensors[i].message}.{sensors[i].signal}" for i in self.decoder.stale(now)})
        changed = stale != self.last_stale
        self.last_stale = stale
        if self.check_drivers:
            faults = []
            for k, idx in enumerate(self.valve_index):
                why = self.feedback.fault(k, now)
                self.msg_feedback.data[idx] = math.nan if why else self.feedback.measured(k)
                if why:
                    faults.append(f"{self.mapping.valves[k].section}: {why}")
            self.pub_feedback.publish(self.msg_feedback)
            changed = changed or faults != self.driver_faults
            self.driver_faults = faults
        if changed:
            self.publish_diagnostics()

    def publish_diagnostics(self) -> None:
        st = DiagnosticStatus(name="hydrodamp_can_bridge: bus", hardware_id=str(self.bus_args["channel"]))
        problems = []
        if not (self.bus_state == "open" or self.bus_state.startswith("replay")):
            problems.append(f"bus {self.bus_state}")
        if self.last_stale:
            problems.append("stale: " + ", ".join(self.last_stale))
        problems += self.driver_faults
        dead = [t.name for t in (self.reader, self.writer) if self.running.is_set() and t.ident and not t.is_alive()]
        if dead:       # an error python-can does not name a bus error ended it: no frames in or out
            problems.append(f"thread {', '.join(dead)} ended (see the log)")
        faults = sum(self.decoder.counts[k] for k in FAULTS)
        if faults:
            problems.append(f"{faults} bad frames/signals (last: {self.decoder.last_fault})")
        st.level = DiagnosticStatus.ERROR if problems and (self.last_stale or self.driver_faults or dead
                                                           or "bus" in problems[0]) else (
            DiagnosticStatus.WARN if problems else DiagnosticStatus.OK)
        st.message = "; ".join(problems) if problems else "ok"
        vals = {"bus": self.bus_state, "stale": ",".join(self.last_stale), "drivers": "; ".join(self.driver_faults)}
        vals.update({k: str(v) for k, v in self.decoder.counts.items()})
        vals.update({k: str(v) for k, v in self.counts.items()})
        st.values = [KeyValue(key=k, value=v) for k, v in vals.items()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return spin_node(CanBridgeNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
