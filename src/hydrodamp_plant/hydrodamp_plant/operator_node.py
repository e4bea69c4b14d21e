"""Operator stand-in: publishes a test cycle's lever commands C_n as sensor_msgs/Joy.

``ros2 run hydrodamp_plant operator --ros-args -p profile:=seed_7_1`` plays the profile once (or in a
loop) on /hydrodamp/operator/joy, axes in the machine's section order.
"""
from __future__ import annotations

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState, Joy

from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.operator_profile import load_profiles
from hydrodamp_common.ros_runtime import declare_table, describe, monotonic_or_sim_clock, spin_node
from hydrodamp_common.topics import OPERATOR_JOY

PARAMETERS = (
    ("machine", "crane", describe("machine description (for the section order)")),
    ("cycles", "", describe("cycles YAML; empty = config/cycles.yaml")),
    ("profile", "seed_7_1", describe("profile name in the cycles file")),
    ("rate_hz", 100.0, describe("Joy publish rate", 1.0, 1000.0)),
    ("start_delay_s", 0.5, describe("wait before the profile's t = 0", 0.0, 60.0)),
    ("loop", False, describe("repeat the profile")),
    ("exit_when_done", True, describe("shut the process down after the profile (when not looping)")),
    ("min_subscribers", 1, describe("start the profile only once this many subscribers matched the Joy topic",
     0, 100, 1, integer=True)),
    ("wait_for_topic", "", describe("start the profile only once a message came on this topic "
     "(JointState, e.g. /hydrodamp/sim/joint_states: the simulator runs)")),
)


class OperatorNode(Node):
    NODE_NAME = "hydrodamp_operator"
    PARAMETERS = PARAMETERS

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        self.now = monotonic_or_sim_clock(self)   # ages in simulated time on a lockstep graph
        gp = self.get_parameter
        self.sections = load_machine(resolve_config(gp("machine").value)).section_names
        cycles = gp("cycles").value or str(config_dir() / "cycles.yaml")
        self.profile = load_profiles(cycles)[gp("profile").value]
        self.pub = self.create_publisher(Joy, OPERATOR_JOY.pattern, 10)
        self.start_delay = gp("start_delay_s").value
        self.min_subscribers = gp("min_subscribers").value
        self.t0 = None  # set once the subscribers have matched: commands sent before are lost
        self.loop, self.exit_when_done = gp("loop").value, gp("exit_when_done").value
        self.ready = not gp("wait_for_topic").value
        if not self.ready:
            self.create_subscription(JointState, gp("wait_for_topic").value, self.on_ready, 10)
        self.create_timer(1.0 / gp("rate_hz").value, self.tick)
        self.get_logger().info(f"playing {self.profile.name} ({self.profile.duration:g} s) on {self.sections}")

    def on_ready(self, _msg) -> None:
        self.ready = True

    def tick(self) -> None:
        if self.t0 is None:
            if self.pub.get_subscription_count() < self.min_subscribers or not self.ready:
                self.pub.publish(Joy(axes=[0.0] * len(self.sections)))
                return
            self.t0 = self.now() + self.start_delay
        t = self.now() - self.t0
        if t > self.profile.duration:
            if self.loop:
                self.t0 += self.profile.duration
                t -= self.profile.duration
            elif self.exit_when_done:
                self.get_logger().info("profile done")
                rclpy.try_shutdown()
                return
        msg = Joy()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.axes = [float(v) for v in self.profile.command(max(t, -1.0), self.sections)]
        self.pub.publish(msg)


def main(argv: list[str] | None = None) -> int:
    return spin_node(OperatorNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
