"""ROS 2 node: the wheel loader's estimator (seed 9.2, 10.1): load mass from p_WR and beta_rel.

The loader has a boom angle sensor (``/hydrodamp/joint_states``, beta_rel), so no H8 position
estimate is needed; this node turns what the machine measures into the estimator topics the
controller reads, exactly as for the crane:

- ``/hydrodamp/estimator/load_mass`` (std_msgs/Float64, kg): Eq. 9.2 from the means over each rest
  period (``loader_load_mass``: the valve current below its dead band, the seed's i_n = 0, or the
  operator's lever at zero with ``command_source:=joy``), zero until the first; with the rod-side pressure when
  it is published (p_WR alone otherwise, the seed's one sensor);
- ``/hydrodamp/estimator/joint_states``: ``<boom>_cylinder`` stroke from the measured angle, then
  beta_rel, per raise-pressure sample.

A NaN or out-of-range pressure or angle holds the last estimate and says so on /diagnostics.
"""
from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState, Joy
from std_msgs.msg import Float64, Float64MultiArray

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
from hydrodamp_common.wheel_loader import cylinder_length_lever

from .loader_load_mass import LoaderLoadEstimator

PARAMETERS = (
    ("machine", "wheel_loader", describe("wheel loader description the estimator assumes")),
    ("sample_rate_hz", 500.0, describe("rate of the pressure samples", 10.0, 5000.0)),
    ("command_source", "valve", describe("rest means 'valve': /hydrodamp/valve/command below the valve's dead band "
     "(the seed's i_n = 0); 'joy': the operator's lever at zero")),
    ("settle_s", 3.0, describe("the lever at zero this long: the means of p_WR and beta_rel give M_L "
     "(3 s: the means of a rough-road drive settle within 3 %)", 0.1, 30.0)),
)
from hydrodamp_common.topics import (
    ESTIMATOR_JOINT_STATES,
    ESTIMATOR_LOAD,
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    VALVE_COMMAND,
)


class LoaderEstimatorNode(Node):
    NODE_NAME = "hydrodamp_loader_estimator"
    PARAMETERS = PARAMETERS

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        self.now = monotonic_or_sim_clock(self)   # ages in simulated time on a lockstep graph
        gp = self.get_parameter
        self.machine = load_machine(resolve_config(gp("machine").value))
        if getattr(self.machine, "kind", "") != "wheel_loader":
            raise ConfigError("machine", gp("machine").value, "is not a wheel loader (kind: wheel_loader); use estimator_node")
        self.boom = self.machine.boom
        self.est = LoaderLoadEstimator(self.machine, 1.0 / gp("sample_rate_hz").value, gp("settle_s").value)
        pr = self.machine.sensors.pressure
        self.p_range = (pr.range_min - 1e5, pr.range_max)
        self.lever, self.beta, self.t_beta = 0.0, math.nan, -math.inf
        self.fault = "no sample yet"
        self.create_subscription(FluidPressure, PRESSURE_RAISE.name(section=self.boom.name), self.on_pressure, SENSOR_QOS)
        # the rod side, where the machine has the sensor: it makes the estimate exact on a rough road
        self.p_lower, self.t_lower = math.nan, -math.inf
        self.create_subscription(FluidPressure, PRESSURE_LOWER.name(section=self.boom.name), self.on_lower, SENSOR_QOS)
        self.create_subscription(JointState, JOINT_STATES.pattern, self.on_angle, SENSOR_QOS)
        if gp("command_source").value not in ("valve", "joy"):
            raise ConfigError("command_source", gp("command_source").value, "must be 'valve' or 'joy'")
        if gp("command_source").value == "joy":
            self.create_subscription(Joy, OPERATOR_JOY.pattern, self.on_joy, SENSOR_QOS)
        else:
            self.dead_band = self.boom.valve.supply_to_workport.start
            self.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern, self.on_command, SENSOR_QOS)
        self.pub_load = self.create_publisher(Float64, ESTIMATOR_LOAD.pattern, SENSOR_PUB_QOS)
        self.pub_js = self.create_publisher(JointState, ESTIMATOR_JOINT_STATES.pattern, SENSOR_PUB_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.msg_js = JointState()
        self.msg_js.name = [f"{self.boom.name}_cylinder", self.boom.angle_name]
        self.msg_load = Float64()
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"load mass of {self.machine.name} from p_WR and {self.boom.angle_name} (seed 9.2)")

    def on_joy(self, msg: Joy) -> None:
        self.lever = float(msg.axes[0]) if len(msg.axes) else 0.0

    def on_command(self, msg: Float64MultiArray) -> None:
        # below the dead band the spool meters nothing: the boom is held as at rest
        i_n = float(msg.data[0]) if len(msg.data) else 0.0
        self.lever = 0.0 if abs(i_n) < self.dead_band else i_n

    def on_angle(self, msg: JointState) -> None:
        if self.boom.angle_name in msg.name:
            self.beta = msg.position[msg.name.index(self.boom.angle_name)]
            self.t_beta = self.now()

    def on_lower(self, msg: FluidPressure) -> None:
        self.p_lower, self.t_lower = msg.fluid_pressure, self.now()

    def on_pressure(self, msg: FluidPressure) -> None:
        p = msg.fluid_pressure
        fault = None
        if not math.isfinite(p) or not self.p_range[0] <= p <= self.p_range[1]:
            fault = f"raise pressure {p!r} Pa unusable"
        elif not math.isfinite(self.beta) or self.now() - self.t_beta > 0.1:
            fault = f"no {self.boom.angle_name} for 0.1 s"
        self.fault = fault
        if fault is None:
            fresh = self.now() - self.t_lower < 0.1 and self.p_range[0] <= self.p_lower <= self.p_range[1]
            st = self.est.step(self.lever, p, self.beta, self.p_lower if fresh else None)
            length, _ = cylinder_length_lever(self.boom.cylinder, self.beta)
            self.msg_js.header.stamp = msg.header.stamp
            self.msg_js.position = [length - self.boom.cylinder.retracted_length, float(self.beta)]
            self.pub_js.publish(self.msg_js)
            self.msg_load.data = float(st.mass)
            self.pub_load.publish(self.msg_load)

    def publish_diagnostics(self) -> None:
        s = self.est.state
        st = DiagnosticStatus(name="hydrodamp_loader_estimator: load mass", hardware_id=self.machine.name)
        st.level = DiagnosticStatus.WARN if self.fault else DiagnosticStatus.OK
        st.message = self.fault or ("settled" if s.settled else "waiting for the lever to rest")
        st.values = [KeyValue(key="load_mass_kg", value=f"{s.mass:.0f}"), KeyValue(key="settled", value=str(s.settled)),
                     KeyValue(key="updates", value=str(s.updates))]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return spin_node(LoaderEstimatorNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
