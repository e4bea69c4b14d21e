"""The valve threshold test over ROS: the suite's sensor topics in, the valve command out.

Sample-driven, as the controller is: each raise-pressure sample of the tested section steps
:class:`~.valve_test.RampProcedure` with the latest lower pressure, joint angle, lever and dead-man,
and the current it returns is published for every section (the others get zero). A watchdog sends
zero and ends the test when no sample came for ``SAMPLE_TIMEOUT_S``. The test runs on a plant node
or a real machine's CAN bridge alike: both publish the same topics. Nothing else may command the
valve meanwhile: :meth:`ValveTestNode.other_commanders` is checked before the first ramp.
"""
from __future__ import annotations

import math
import threading
import time

from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState, Joy
from std_msgs.msg import Bool, Float64MultiArray

from hydrodamp_common.machine import Machine
from hydrodamp_common.ros_runtime import SENSOR_PUB_QOS, SENSOR_QOS
from hydrodamp_common.topics import (
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    TUNING_ENABLE,
    VALVE_COMMAND,
)

from .valve_test import RampProcedure, RampSettings

SAMPLE_TIMEOUT_S = 0.2      # no pressure sample for this long: zero current, the test ends
ENABLE_TIMEOUT_S = 0.3      # the dead-man's last True older than this counts as released
HOLD_ENABLE_HZ = 20.0


class ValveTestNode(Node):
    NODE_NAME = "hydrodamp_valve_test"

    def __init__(self, machine: Machine, section: str, settings: RampSettings, angle_topic: str = JOINT_STATES.pattern,
                 hold_enable: bool = False) -> None:
        super().__init__(self.NODE_NAME)
        self.names = machine.section_names
        self.k = self.names.index(section)
        self.angle_name = machine.sections[self.k].joint.angle_name
        self.proc = RampProcedure(settings)
        self.lock = threading.Lock()
        self.finished = threading.Event()
        self.p_wl = math.nan
        self.angle = math.nan
        self.lever = 0.0
        self.enable_held, self.t_enable = False, -math.inf
        self.t_sample = time.monotonic()
        self.t0 = None
        self.samples = 0
        self.stopped: str | None = None
        self.pub = self.create_publisher(Float64MultiArray, VALVE_COMMAND.pattern, SENSOR_PUB_QOS)
        self.create_subscription(FluidPressure, PRESSURE_RAISE.name(section=section), self.on_raise, SENSOR_QOS)
        self.create_subscription(FluidPressure, PRESSURE_LOWER.name(section=section), self.on_lower, SENSOR_QOS)
        self.create_subscription(JointState, angle_topic, self.on_angles, SENSOR_QOS)
        self.create_subscription(Joy, OPERATOR_JOY.pattern, self.on_joy, 10)
        self.create_subscription(Bool, TUNING_ENABLE.pattern, self.on_enable, 10)
        self.enable_pub = self.create_publisher(Bool, TUNING_ENABLE.pattern, 10) if hold_enable else None
        if hold_enable:
            self.create_timer(1.0 / HOLD_ENABLE_HZ, lambda: self.enable_pub.publish(Bool(data=True)))
        self.create_timer(0.05, self.watchdog)

    def other_commanders(self) -> int:
        """Publishers on the valve command besides this node (a controller left running)."""
        return max(0, self.count_publishers(VALVE_COMMAND.pattern) - 1)

    def on_lower(self, m: FluidPressure) -> None:
        self.p_wl = m.fluid_pressure

    def on_angles(self, m: JointState) -> None:
        if self.angle_name in m.name:
            self.angle = m.position[list(m.name).index(self.angle_name)]

    def on_joy(self, m: Joy) -> None:
        if self.k < len(m.axes):
            self.lever = float(m.axes[self.k])

    def on_enable(self, m: Bool) -> None:
        self.enable_held, self.t_enable = bool(m.data), time.monotonic()

    def on_raise(self, m: FluidPressure) -> None:
        if self.finished.is_set():
            return
        now = time.monotonic()
        t = m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
        if self.t0 is None:
            self.t0 = t
        enabled = self.enable_held and now - self.t_enable <= ENABLE_TIMEOUT_S
        with self.lock:
            self.t_sample = now
            self.samples += 1
            if math.isnan(self.angle) or math.isnan(self.p_wl):
                i = 0.0                       # the other topics not heard yet: nothing to test with
            else:
                i = self.proc.step(t - self.t0, m.fluid_pressure, self.p_wl, self.angle, self.lever, enabled)
            self.send(i)
            if self.proc.done:
                self.finish(self.proc.aborted)

    def send(self, i: float) -> None:
        u = [0.0] * len(self.names)
        u[self.k] = i
        self.pub.publish(Float64MultiArray(data=u))

    def finish(self, why: str | None) -> None:
        self.stopped = why
        for _ in range(3):
            self.send(0.0)
        self.finished.set()

    def watchdog(self) -> None:
        with self.lock:
            if self.finished.is_set():
                return
            if self.samples and time.monotonic() - self.t_sample > SAMPLE_TIMEOUT_S:
                self.proc.state = "aborted"
                self.proc.aborted = f"no pressure sample for {SAMPLE_TIMEOUT_S:g} s"
                self.finish(self.proc.aborted)
            elif self.other_commanders():
                # discovery on a loaded host can take longer than the check before the first ramp: a
                # controller found later (or started later) makes the ramps meaningless and must not
                # fight the test's current, so the test ends at once, as refused
                self.proc.state = "aborted"
                self.proc.aborted = "refused"
                self.finish("refused")
