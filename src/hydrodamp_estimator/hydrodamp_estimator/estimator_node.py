"""ROS 2 node around block H9: pressures + valve current in, strokes, load mass and tip IMU out.

A sample is the set of workport pressures (and supply/tank with ``sensors:=full``) that share one
stamp; the estimator steps once per complete sample, at the rate the pressures come. An unusable
sample (NaN, or outside the sensor's range) is not stepped: the last valid state is held and
republished with the IMU covariance set to -1 (invalid), and /diagnostics says which sensor. No
complete sample for ``stale_timeout_s`` is reported the same way. Either recovers by itself.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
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
from hydrodamp_common.sensor_plausibility import SectionPlausibility
from hydrodamp_common.sensor_plausibility import config_for as plausibility_config
from hydrodamp_common.topics import (
    ESTIMATOR_IMU,
    ESTIMATOR_JOINT_STATES,
    ESTIMATOR_LOAD,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SUPPLY_PRESSURE,
    TANK_PRESSURE,
    VALVE_COMMAND,
)

from .h9 import H9Estimator

# how long an incomplete sample waits for its last topic before it is given up
REORDER_WINDOW_S = 0.02


PARAMETERS = (
    ("machine", "crane", describe("machine description the estimator assumes (may differ from the plant's)")),
    ("sensors", "workport", describe("'workport': p_WR, p_WL only (constant-flow supply, seed 6.2); "
     "'full': also supply and tank pressure (6.4)")),
    ("sample_rate_hz", 500.0, describe("rate of the pressure samples (the estimator's time step)", 10.0, 5000.0)),
    ("command_source", "valve", describe("'valve': /hydrodamp/valve/command; 'joy': /hydrodamp/operator/joy "
     "(open-loop machine without controller)")),
    ("command_timeout_s", 0.1, describe("a valve command older than this means neutral, as at the valve driver",
     0.005, 10.0)),
    ("stale_timeout_s", 0.05, describe("no complete pressure sample for this long: estimate invalid", 0.005, 10.0)),
    ("filter_cutoff_hz", 12.0, describe("Butterworth cut-off for rate and acceleration (7.5.3)", 1.0, 200.0)),
)


class EstimatorNode(Node):
    NODE_NAME = "hydrodamp_estimator"
    PARAMETERS = PARAMETERS

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        self.now = monotonic_or_sim_clock(self)   # ages in simulated time on a lockstep graph
        gp = self.get_parameter
        if gp("sensors").value not in ("workport", "full"):
            raise ConfigError("sensors", gp("sensors").value, "must be 'workport' or 'full'")
        if gp("command_source").value not in ("valve", "joy"):
            raise ConfigError("command_source", gp("command_source").value, "must be 'valve' or 'joy'")
        self.machine = load_machine(resolve_config(gp("machine").value))
        self.names = self.machine.section_names
        self.dt = 1.0 / gp("sample_rate_hz").value
        self.full = gp("sensors").value == "full"
        self.h9 = H9Estimator(self.machine, self.dt, gp("sensors").value, cutoff_hz=gp("filter_cutoff_hz").value)
        # one step of a throwaway estimator loads every compiled function from numba's cache now
        # (up to a second in a new process), not on the first samples of a motion
        n = len(self.machine.sections)
        H9Estimator(self.machine, self.dt, gp("sensors").value).step(np.full(n, 1e5), np.full(n, 1e5), np.zeros(n),
                                                                    1e5, 1e5)
        pr = self.machine.sensors.pressure
        self.p_range = (pr.range_min, pr.range_max)
        # frozen and contradictory readings (sensor_plausibility): invalid like a NaN, named
        self.plausibility = [SectionPlausibility(plausibility_config(self.machine, k),
                                                 (f"{s} raise pressure", f"{s} lower pressure"))
                             for k, s in enumerate(self.names)]
        self.stale_timeout = gp("stale_timeout_s").value
        self.command_timeout = gp("command_timeout_s").value
        # (receive time on the node clock, command): the sample stamped t used the command in force at t,
        # however late this node gets to process it
        self.commands: deque[tuple[float, np.ndarray]] = deque(maxlen=2000)

        self.topics = [t.name(section=s) for t in (PRESSURE_RAISE, PRESSURE_LOWER) for s in self.names]
        if self.full:
            self.topics += [SUPPLY_PRESSURE.pattern, TANK_PRESSURE.pattern]
        # deep queues: the executor takes the topics in turns and a burst must not overflow them
        deep = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
        for i, t in enumerate(self.topics):
            self.create_subscription(FluidPressure, t, lambda m, i=i: self.on_pressure(i, m), deep)
        if gp("command_source").value == "valve":
            self.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern, lambda m: self.on_command(m.data), SENSOR_QOS)
        else:
            self.create_subscription(Joy, OPERATOR_JOY.pattern,
                                     lambda m: self.on_command(m.axes, m.header.stamp), SENSOR_QOS)
        self.pub_js = self.create_publisher(JointState, ESTIMATOR_JOINT_STATES.pattern, SENSOR_PUB_QOS)
        self.pub_mass = self.create_publisher(Float64, ESTIMATOR_LOAD.pattern, SENSOR_PUB_QOS)
        self.acc_names = [a.name for a in self.machine.sensors.accelerometers]
        self.pub_imu = [self.create_publisher(Imu, ESTIMATOR_IMU.name(accelerometer=a), SENSOR_PUB_QOS) for a in self.acc_names]
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)

        self.pending: dict[tuple[int, int], dict[int, float]] = {}
        self.last_sample_wall = -math.inf
        self.last = None              # last valid Estimate
        self.problem = "no pressure sample yet"
        self.counts = {"samples": 0, "missed": 0, "rejected": 0, "stale": 0, "implausible": 0}
        self.last_stamp = None
        self._was_stale = False
        self._make_messages()
        self.create_timer(0.02, self.check_stale)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"H9 estimator for {self.machine.name} ({', '.join(self.names)}), sensors={gp('sensors').value}")

    # -- inputs ------------------------------------------------------------------------------
    def on_command(self, values, stamp=None) -> None:
        """A command is timed by its sender's stamp where it has one (Joy): the receive time lags by
        whatever backlog this node's executor has at that moment, differently at each lever edge."""
        v = np.asarray(list(values)[:len(self.names)] + [0.0] * (len(self.names) - len(values)), float)
        if not np.all(np.isfinite(v)):
            return
        t = stamp.sec + 1e-9 * stamp.nanosec if stamp is not None and (stamp.sec or stamp.nanosec) else None
        if t is None:
            t = self.get_clock().now().nanoseconds * 1e-9
        if self.commands and t < self.commands[-1][0]:
            return  # out of order: an older command arriving late changes nothing already stepped
        self.commands.append((t, np.clip(v, -1.0, 1.0)))

    def command_at(self, t: float) -> np.ndarray:
        """The valve current in force at time t: the last command received by then, unless older
        than the timeout (the valve driver is in neutral then)."""
        # samples come in stamp order, so the command sought is one of the last few: search from the end
        for t_c, value in reversed(self.commands):
            if t_c <= t:
                return value if t - t_c <= self.command_timeout else np.zeros(len(self.names))
        return np.zeros(len(self.names))

    def on_pressure(self, i: int, msg: FluidPressure) -> None:
        key = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        self.pending.setdefault(key, {})[i] = msg.fluid_pressure
        self._drain(key)

    def _drain(self, newest: tuple[int, int]) -> None:
        """Step the complete samples in stamp order. The executor takes the topics' queues in turns,
        so samples complete out of order; an incomplete one is given up only once it is
        ``REORDER_WINDOW_S`` older than the newest message."""
        t_new = newest[0] + 1e-9 * newest[1]
        for key in sorted(self.pending):
            sample = self.pending[key]
            if len(sample) == len(self.topics):
                del self.pending[key]
                self.on_sample(key, np.array([sample[j] for j in range(len(self.topics))]))
            elif t_new - (key[0] + 1e-9 * key[1]) > REORDER_WINDOW_S:
                del self.pending[key]          # counted as missed when the next sample steps
            else:
                break

    def on_sample(self, key, p: np.ndarray) -> None:
        n = len(self.names)
        bad = [self.topics[j] for j in range(len(p))
               if not math.isfinite(p[j]) or not self.p_range[0] <= p[j] <= self.p_range[1]]
        self.last_sample_wall = self.now()
        if bad:
            self.counts["rejected"] += 1
            self.problem = f"invalid pressure (NaN or outside {self.p_range[0] / 1e5:g}-{self.p_range[1] / 1e5:g} bar): " + ", ".join(bad)
            self.publish(key, valid=False)
            return
        p_s, p_t = (p[2 * n], p[2 * n + 1]) if self.full else (None, None)
        # Eq. 6.37 integrates the flow sample by sample: a lost sample would lose its flow, so step
        # once per sample period elapsed since the last complete sample (inputs held), at most 10
        t = key[0] + 1e-9 * key[1]
        periods = 1 if self.last_stamp is None else int(min(max(round((t - self.last_stamp) / self.dt), 1), 10))
        current = self.command_at(t)
        implausible = [r for k in range(n)
                       if (r := self.plausibility[k].step(p[k], p[n + k], float(current[k]), self.dt * periods, p_s))]
        if implausible:
            self.counts["implausible"] += 1
            self.last_stamp = t
            self.problem = "implausible pressure: " + "; ".join(implausible)
            self.publish(key, valid=False)
            return
        self.problem = ""
        self.counts["samples"] += 1
        self.counts["missed"] += periods - 1
        self.last_stamp = t
        for _ in range(periods):
            est = self.h9.step(p[:n], p[n:2 * n], current, p_s, p_t)
        if all(np.all(np.isfinite(v)) for v in (est.stroke, est.stroke_rate, est.force, est.angle, est.accelerometers)):
            self.last = est
            self.publish(key, valid=True)
        else:  # never publish NaN: keep the last valid state
            self.problem = "estimate not finite: holding the last valid state"
            self.publish(key, valid=False)

    def check_stale(self) -> None:
        stale = self.now() - self.last_sample_wall > self.stale_timeout
        if stale and not self._was_stale and self.last_sample_wall > -math.inf:
            self.counts["stale"] += 1
            self.problem = f"stale: no complete pressure sample for {self.stale_timeout * 1e3:.0f} ms"
            self.publish_diagnostics()
        self._was_stale = stale

    # -- outputs -----------------------------------------------------------------------------
    def _make_messages(self) -> None:
        """One message per publisher, filled in place (rclpy serialises at publish)."""
        self.msg_js = JointState()
        self.msg_js.name = [f"{s}_cylinder" for s in self.names] + [s.joint.angle_name for s in self.machine.sections]
        self.msg_mass = Float64()
        self.msg_imu = []
        for name in self.acc_names:
            m = Imu()
            m.header.frame_id = name
            m.orientation_covariance[0] = -1.0
            self.msg_imu.append(m)

    def publish(self, key, valid: bool) -> None:
        est = self.last
        if est is None:
            return
        stamp = Time(sec=key[0], nanosec=key[1])
        js = self.msg_js
        js.header.stamp = stamp
        js.position = est.stroke.tolist() + est.angle.tolist()
        js.velocity = est.stroke_rate.tolist() + est.angle_rate.tolist()
        js.effort = est.force.tolist() + [0.0] * len(self.names)
        self.pub_js.publish(js)
        self.msg_mass.data = float(est.load_mass)
        self.pub_mass.publish(self.msg_mass)
        for pub, m, a in zip(self.pub_imu, self.msg_imu, est.accelerometers):
            m.header.stamp = stamp
            m.linear_acceleration.x, m.linear_acceleration.y = float(a[0]), float(a[1])
            m.angular_velocity.z = float(a[2])
            # covariance -1: "not valid" while the inputs are unusable, else unknown (0)
            m.linear_acceleration_covariance[0] = 0.0 if valid else -1.0
            pub.publish(m)

    def publish_diagnostics(self) -> None:
        st = DiagnosticStatus(name="hydrodamp_estimator: H9", hardware_id=self.machine.name)
        stale = self.now() - self.last_sample_wall > self.stale_timeout
        if self.problem or stale:
            st.level = DiagnosticStatus.ERROR
            st.message = self.problem or f"stale: no complete pressure sample for {self.stale_timeout * 1e3:.0f} ms"
        else:
            st.level = DiagnosticStatus.OK
            st.message = "valid"
        est = self.last
        vals = {"valid": str(not (self.problem or stale)).lower()}
        if est is not None:
            vals.update({f"{n}_motion_case": c.value for n, c in zip(self.names, est.cases)})
            vals["load_mass_kg"] = f"{est.load_mass:.0f}"
            vals["load_settled"] = str(est.load_settled).lower()
        vals.update({k: str(v) for k, v in self.counts.items()})
        st.values = [KeyValue(key=k, value=v) for k, v in vals.items()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return spin_node(EstimatorNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
