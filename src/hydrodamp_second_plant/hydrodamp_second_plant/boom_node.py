"""The second plant as a node in the live graph: the suite's sensor topics out, its valve command in.

It publishes what the machine's transducers would, on the suite's topics (docs/topics.md): both
workport pressures of ``boom``, the supply pressure, the tip accelerometer's ``Imu`` (x along the
link, y across it, z the rate), the boom inclinometer's angle (``theta``), and the noise-free truth on the simulator's joint-state topic
(angle, then stroke); it takes ``Float64MultiArray`` valve currents and centres the spool when none
came for ``command_timeout_s``; ``/hydrodamp/sim/reset`` (std_srvs/Trigger) puts the boom back at
rest at ``initial_deg``, as the live tuner asks between episodes. The boom steps in real time on its own thread with absolute
deadlines (a late sample is still taken), as the suite's plant node does.

    python -m hydrodamp_second_plant.boom_node --ros-args -p load_kg:=300.0 -p variant:=sinker
"""
from __future__ import annotations

import math
import sys
import threading
import time
from dataclasses import replace

import rclpy
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from hydrodamp_common.errors import ConfigError
from hydrodamp_common.ros_runtime import SENSOR_PUB_QOS, SENSOR_QOS, declare_table, describe, spin_node
from hydrodamp_common.topics import (
    IMU,
    JOINT_STATES,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SIM_JOINT_STATES,
    SIM_RESET,
    SUPPLY_PRESSURE,
    VALVE_COMMAND,
)

from .open_centre_boom import SINKER, BoomParams, OpenCentreBoom

VARIANTS = {"nominal": BoomParams(), "sinker": SINKER}

PARAMETERS = (
    ("variant", "nominal", describe(f"the boom: {', '.join(VARIANTS)} (open_centre_boom.SINKER)")),
    ("load_kg", 0.0, describe("load at the tip", 0.0, 2000.0)),
    ("initial_deg", 35.0, describe("boom angle at the start", 5.0, 60.0)),
    ("rate_hz", 500.0, describe("sensor sample and publish rate", 50.0, 2000.0)),
    ("command_timeout_s", 0.1, describe("the spool centres when no command came for this long", 0.005, 10.0)),
    ("sensor_noise", True, describe("add the transducers' noise")),
    ("seed", 0, describe("random seed of the sensor noise", 0, 2**31 - 1, 1, integer=True)),
)


class BoomNode(Node):
    NODE_NAME = "hydrodamp_second_plant"
    PARAMETERS = PARAMETERS

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        gp = self.get_parameter
        variant = gp("variant").value
        if variant not in VARIANTS:
            raise ConfigError("variant", variant, f"must be one of {', '.join(VARIANTS)}")
        params = replace(VARIANTS[variant], load_kg=gp("load_kg").value, initial_deg=gp("initial_deg").value)
        self.boom = OpenCentreBoom(params, seed=gp("seed").value, noise=gp("sensor_noise").value)
        self.period = 1.0 / gp("rate_hz").value
        self.timeout = gp("command_timeout_s").value
        self.command, self.t_command = 0.0, -math.inf
        self.lock = threading.Lock()
        self.stopping = threading.Event()
        self.pubs = [self.create_publisher(FluidPressure, t, SENSOR_PUB_QOS)
                     for t in (PRESSURE_RAISE.name(section="boom"), PRESSURE_LOWER.name(section="boom"),
                               SUPPLY_PRESSURE.pattern)]
        self.msgs = [FluidPressure() for _ in self.pubs]
        self.pub_imu = self.create_publisher(Imu, IMU.name(accelerometer="tip"), SENSOR_PUB_QOS)
        self.msg_imu = Imu()
        self.pub_angle = self.create_publisher(JointState, JOINT_STATES.pattern, SENSOR_PUB_QOS)
        self.msg_angle = JointState(name=["theta"])
        self.pub_truth = self.create_publisher(JointState, SIM_JOINT_STATES.pattern, SENSOR_PUB_QOS)
        self.msg_truth = JointState(name=["boom"])
        self.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern, self.on_command, SENSOR_QOS)
        # the live tuner puts the boom back at its start between episodes, as on the suite's plant node
        self.tick_lock = threading.Lock()
        self.create_service(Trigger, SIM_RESET, self.on_reset)
        self.loop = threading.Thread(target=self.run_loop, daemon=True)
        self.get_logger().info(f"second plant ({variant}), {params.load_kg:g} kg, {1.0 / self.period:g} Hz")

    def on_command(self, msg: Float64MultiArray) -> None:
        if len(msg.data):
            with self.lock:
                c = float(msg.data[0])
                self.command = c if c == c else 0.0     # a NaN current: the driver's neutral
                self.t_command = time.monotonic()

    def on_reset(self, request, response):
        """The boom at rest at its initial angle again, the valve centred (std_srvs/Trigger)."""
        with self.tick_lock:
            self.boom.reset()
            with self.lock:
                self.command, self.t_command = 0.0, -math.inf
        response.success = True
        response.message = "second plant reset to its initial angle at rest"
        self.get_logger().info(response.message)
        return response

    def start(self) -> None:
        self.loop.start()

    def stop(self) -> None:
        self.stopping.set()
        if self.loop.is_alive():
            self.loop.join(timeout=2.0)

    def run_loop(self) -> None:
        # the executor thread must hand the GIL back when a sample is due: with the default 5 ms
        # switch interval the loop lost ticks beside the 500 Hz command callbacks on a loaded
        # machine and the simulated boom fell behind the wall clock (as hydrodamp_plant's node)
        sys.setswitchinterval(2e-4)
        next_t = time.monotonic()
        while not self.stopping.is_set() and rclpy.ok():
            next_t += self.period
            delay = next_t - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
            elif delay < -10 * self.period:
                next_t = time.monotonic()          # too far behind: give the lag up
            try:
                self.tick()
            except Exception as e:  # noqa: BLE001 - a publish racing shutdown is not a failure
                if rclpy.ok() and not self.stopping.is_set():
                    self.get_logger().fatal(f"sample loop failed: {e!r}")
                    rclpy.try_shutdown()
                return

    def tick(self) -> None:
        with self.tick_lock:
            self._tick()

    def _tick(self) -> None:
        with self.lock:
            fresh = time.monotonic() - self.t_command <= self.timeout
            current = self.command if fresh else 0.0
        self.boom.step([current], self.period)
        stamp = self.get_clock().now().to_msg()
        rd = self.boom.read_sensors()
        for pub, m, p in zip(self.pubs, self.msgs, (rd.p_wr[0], rd.p_wl[0], rd.p_supply)):
            m.header.stamp = stamp
            m.fluid_pressure = float(p)
            pub.publish(m)
        m = self.msg_imu
        m.header.stamp = stamp
        a = rd.accelerometers[0]
        m.linear_acceleration.x, m.linear_acceleration.y, m.angular_velocity.z = float(a[0]), float(a[1]), float(a[2])
        self.pub_imu.publish(m)
        self.msg_angle.header.stamp = stamp
        self.msg_angle.position = [float(rd.angles[0])]
        self.pub_angle.publish(self.msg_angle)
        tr = self.boom.truth().sections[0]
        js = self.msg_truth
        js.header.stamp = stamp
        js.position = [float(tr.angle), float(tr.stroke)]
        js.velocity = [float(tr.rate), float(tr.stroke_rate)]
        self.pub_truth.publish(js)


def main(argv: list[str] | None = None) -> int:
    return spin_node(BoomNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
