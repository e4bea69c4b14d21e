"""ROS 2 node around the simulator: publishes what the machine's sensors would, takes valve currents.

Topic contract (namespace /hydrodamp, SI): see docs/topics.md. Parameters are declared with
descriptions and ranges; ``ros2 run hydrodamp_plant plant_node --ros-args -p machine:=crane``.
"""
from __future__ import annotations

import math
import sys
import threading
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.exceptions import InvalidHandle
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger

from hydrodamp_common.config_files import resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.ros_runtime import (
    SENSOR_PUB_QOS,
    SENSOR_QOS,
    declare_table,
    describe,
    seconds_of,
    spin_node,
    stamp_of,
)
from hydrodamp_common.topics import (
    ESTIMATOR_JOINT_STATES,
    IMU,
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SIM_JOINT_STATES,
    SIM_RESET,
    SIM_SUPPLY_POWER,
    SUPPLY_PRESSURE,
    TANK_PRESSURE,
    VALVE_COMMAND,
)

from .simulator import make_simulator

PARAMETERS = (
    ("machine", "crane", describe("machine description: a name in config/ or a YAML path")),
    ("rate_hz", 500.0, describe("sensor sample and publish rate", 10.0, 2000.0)),
    ("clock", "wall", describe("'wall': real time, stamps from the node clock; "
     "'sim': publish /clock with simulated time (use_sim_time for the others)")),
    ("time_scale", 1.0, describe("clock=sim only: simulated seconds per wall second", 0.1, 100.0)),
    ("operator_passthrough", False, describe("drive the valves with /hydrodamp/operator/joy (open loop, no controller)")),
    ("command_timeout_s", 0.1, describe("valve returns to neutral when no command came for this long", 0.005, 10.0)),
    ("sensor_noise", True, describe("add the sensor model's noise and quantisation")),
    ("seed", 0, describe("random seed of the sensor noise", 0, 2**31 - 1, 1, integer=True)),
    ("load_kg", -1.0, describe("load at the tip; -1 keeps the machine description's", -1.0, 1e5)),
    ("initial_deg", [math.nan], describe("initial published joint angles per section (deg); NaN keeps the description's")),
    ("lockstep", False, describe("clock=sim only: advance a sample only once the controller's command for the "
                                 "previous one has arrived (software-in-the-loop: the graph's timing cannot "
                                 "change the result); never faster than time_scale")),
    ("lockstep_estimator", False, describe("lockstep: wait for the estimator's output for the sample as well")),
    ("lockstep_timeout_s", 2.0, describe("lockstep: wall time to wait for a command before stepping on with "
                                         "the last one (counted and reported)", 0.01, 60.0)),
)


class PlantNode(Node):
    NODE_NAME = "hydrodamp_plant"
    PARAMETERS = PARAMETERS

    def __init__(self) -> None:
        super().__init__(self.NODE_NAME)
        declare_table(self, PARAMETERS)
        gp = self.get_parameter
        path = resolve_config(gp("machine").value)
        machine = load_machine(path)         # ConfigError: refused at start, spin_node says why
        load = gp("load_kg").value
        if load >= 0:
            machine = machine.with_load(load)
        self.machine = machine
        self.names = machine.section_names
        init = list(gp("initial_deg").value)
        angles = None
        if len(init) == len(self.names):
            angles = {n: math.radians(a) for n, a in zip(self.names, init) if math.isfinite(a)} or None
        self.sim = make_simulator(machine, seed=gp("seed").value, noise=gp("sensor_noise").value, initial_angles=angles)
        self.clock_offset = 0.0             # simulated time run before the last reset (clock_now)
        self.rate = gp("rate_hz").value
        self.period = 1.0 / self.rate
        if gp("clock").value not in ("wall", "sim"):
            raise ConfigError("clock", gp("clock").value, "must be 'wall' or 'sim'")
        self.sim_clock = gp("clock").value == "sim"
        self.passthrough = gp("operator_passthrough").value
        self.timeout = gp("command_timeout_s").value
        self.lockstep = gp("lockstep").value
        if self.lockstep and not self.sim_clock:
            raise ConfigError("lockstep", True, "needs clock:=sim (the other nodes then run on /clock with use_sim_time)")
        self.lockstep_estimator = self.lockstep and gp("lockstep_estimator").value
        self.lockstep_timeout = gp("lockstep_timeout_s").value
        self.arrived = threading.Condition()
        self.commands_arrived = 0           # commands (or, with passthrough, Joys) received
        self.estimate_stamp = -math.inf     # the newest estimator sample's stamp, s

        self.pub_raise = [self.create_publisher(FluidPressure, PRESSURE_RAISE.name(section=n), SENSOR_PUB_QOS) for n in self.names]
        self.pub_lower = [self.create_publisher(FluidPressure, PRESSURE_LOWER.name(section=n), SENSOR_PUB_QOS) for n in self.names]
        self.pub_supply = self.create_publisher(FluidPressure, SUPPLY_PRESSURE.pattern, SENSOR_PUB_QOS)
        self.pub_tank = self.create_publisher(FluidPressure, TANK_PRESSURE.pattern, SENSOR_PUB_QOS)
        self.pub_imu = [self.create_publisher(Imu, IMU.name(accelerometer=a.name), SENSOR_PUB_QOS) for a in machine.sensors.accelerometers]
        self.imu_axes = [a.message_axes for a in machine.sensors.accelerometers]
        # a machine with angle sensors (the wheel loader's beta_rel, a crane-type description's
        # sensors.angles) publishes what they read
        has_angles = any(getattr(machine.sensors, a, None) is not None for a in ("boom_angle", "angles"))
        self.pub_angles = self.create_publisher(JointState, JOINT_STATES.pattern, SENSOR_PUB_QOS) if has_angles else None
        self.pub_truth = self.create_publisher(JointState, SIM_JOINT_STATES.pattern, SENSOR_PUB_QOS)
        self.pub_power = self.create_publisher(Float64MultiArray, SIM_SUPPLY_POWER.pattern, SENSOR_PUB_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.pub_clock = self.create_publisher(Clock, "/clock", 10) if self.sim_clock else None
        self.create_subscription(Float64MultiArray, VALVE_COMMAND.pattern, self.on_command, SENSOR_QOS)
        if self.passthrough:
            self.create_subscription(Joy, OPERATOR_JOY.pattern, self.on_joy, SENSOR_QOS)
        if self.lockstep_estimator:
            self.create_subscription(JointState, ESTIMATOR_JOINT_STATES.pattern, self.on_estimate, SENSOR_QOS)
        self.create_service(Trigger, SIM_RESET, self.on_reset)

        self.command = np.zeros(len(self.names))
        self.last_command_wall = -math.inf
        self.samples_published, self.last_stamp_ns = 0, 0
        self.counts = {"clamped": 0, "nan": 0, "wrong_length": 0, "timeouts": 0, "overruns": 0, "lockstep_timeouts": 0}
        self.timed_out = True
        self._make_messages()
        self.tick_period = self.period / (gp("time_scale").value if self.sim_clock else 1.0)
        self.tick_lock = threading.Lock()
        self.stopping = threading.Event()
        self.failed = False
        self.loop = threading.Thread(target=self.run_loop, name="plant_loop", daemon=True)
        self.create_timer(1.0, self.publish_diagnostics)
        self.get_logger().info(f"simulating {machine.name} ({', '.join(self.names)}) from {path} at {self.rate:g} Hz, "
                               f"clock={'sim' if self.sim_clock else 'wall'}, passthrough={self.passthrough}")

    # -- inputs ----------------------------------------------------------------------------------
    def _accept(self, values) -> None:
        v = np.asarray(values, float)
        if v.shape != (len(self.names),):
            self.counts["wrong_length"] += 1
            return
        if not np.all(np.isfinite(v)):
            self.counts["nan"] += 1  # ignored: the previous command stays until the timeout
            return
        if np.any(np.abs(v) > 1.0):
            self.counts["clamped"] += 1
            v = np.clip(v, -1.0, 1.0)
        self.command = v
        # the command's age counts in the plant's own time: simulated on a sim clock (a lockstep
        # graph may take longer than the timeout in wall time between two samples)
        self.last_command_wall = self.clock_now() if self.sim_clock else time.monotonic()
        with self.arrived:
            self.commands_arrived += 1
            self.arrived.notify_all()

    def on_command(self, msg: Float64MultiArray) -> None:
        if not self.passthrough:
            self._accept(msg.data)

    def on_joy(self, msg: Joy) -> None:
        axes = list(msg.axes)[:len(self.names)]
        self._accept(axes + [0.0] * (len(self.names) - len(axes)))

    def on_estimate(self, msg: JointState) -> None:
        with self.arrived:
            self.estimate_stamp = seconds_of(msg.header.stamp)
            self.arrived.notify_all()

    def _await_step(self, count: int, stamp_s: float) -> None:
        """Lockstep: until the controller's command for the sample just published has arrived (a
        command received after it), and with lockstep_estimator the estimator's output stamped with
        it; after lockstep_timeout_s the sample steps on with the last command (counted)."""
        # with the operator driving the valves (passthrough) no controller answers each sample: only
        # the estimator is waited for, if asked
        if self.passthrough and not self.lockstep_estimator:
            return

        def ready() -> bool:
            commanded = self.passthrough or self.commands_arrived > count
            return commanded and (not self.lockstep_estimator or self.estimate_stamp >= stamp_s - 1e-9)
        with self.arrived:
            if not self.arrived.wait_for(ready, timeout=self.lockstep_timeout):
                self.counts["lockstep_timeouts"] += 1

    def clock_now(self) -> float:
        """The simulated time /clock publishes (clock=sim): the simulator's time plus what it ran
        before its resets, so the graph's clock never runs backwards (the other nodes' timers,
        staleness checks and a live tuner's lever go by it)."""
        return self.clock_offset + self.sim.time

    def on_reset(self, request, response):
        with self.tick_lock:
            self.clock_offset += self.sim.time
            self.sim.reset()
            self.command[:] = 0.0
        response.success = True
        response.message = "simulator reset to the configured initial state"
        self.get_logger().info(response.message)
        return response

    # -- the sample loop -------------------------------------------------------------------------
    def start(self) -> None:
        self.loop.start()

    def run_loop(self) -> None:
        """Sample loop on its own thread, paced by absolute deadlines.

        An rclpy timer drops the periods it wakes up late for (rcl re-aligns to its period grid)
        and the Python executor wakes late often enough at 500 Hz that the simulated machine ran at
        half speed. Here a late sample is still taken (sim time stays locked to the wall clock);
        only a lag of more than 10 periods is given up on and counted as an overrun.
        """
        # the executor thread must hand the GIL back promptly when a sample is due (default 5 ms)
        sys.setswitchinterval(2e-4)
        next_t = time.monotonic()
        while not self.stopping.is_set() and rclpy.ok():
            next_t += self.tick_period
            delay = next_t - time.monotonic()
            # sleep() wakes ~0.1 ms late here; polling the last 0.3 ms took the period's p99 from
            # ~2.5 to ~2.1 ms but cost 15 % of a core, more than the suite can spare.
            # The deadlines stay absolute, so the rate does not drift.
            if delay > 0.0:
                time.sleep(delay)
            if self.lockstep and delay < 0.0:
                next_t = time.monotonic()       # behind the wall clock by design: never catch up faster
            elif delay < -10 * self.tick_period:
                self.counts["overruns"] += 1
                next_t = time.monotonic()
            try:
                with self.arrived:
                    count = self.commands_arrived
                with self.tick_lock:
                    self.tick()
                if self.lockstep and not self.stopping.is_set():
                    self._await_step(count, self.clock_now())
            except Exception as e:  # noqa: BLE001 - a publish racing shutdown is not a failure
                time.sleep(0.05)   # SIGINT shuts the context down a moment after publishing starts failing
                if rclpy.ok() and not self.stopping.is_set():
                    # a silent plant is worse than a dead one: say why and end the process (exit 1)
                    self.get_logger().fatal(f"sample loop failed: {e!r}")
                    self.failed = True
                    rclpy.try_shutdown()
                return

    def stop(self) -> None:
        self.stopping.set()
        if self.loop.is_alive():
            self.loop.join(timeout=2.0)
        # the last word: how many samples went out and the last one's stamp, so a recording can be
        # checked for every message (bench/record_throughput.py, the recorder's test)
        try:
            self.publish_diagnostics()
        except (InvalidHandle, _rclpy.RCLError):
            pass    # the context is already shut down

    def tick(self) -> None:
        now_wall = self.clock_now() if self.sim_clock else time.monotonic()
        stale = now_wall - self.last_command_wall > self.timeout
        if stale and not self.timed_out:
            self.counts["timeouts"] += 1
        self.timed_out = stale
        self.sim.step(np.zeros(len(self.names)) if stale else self.command, self.period)

        if self.sim_clock:
            stamp = stamp_of(self.clock_now())
            self.pub_clock.publish(Clock(clock=stamp))
        else:
            stamp = self.get_clock().now().to_msg()
        reading = self.sim.read_sensors()
        for k in range(len(self.names)):
            self._pressure(self.pub_raise[k], self.msg_raise[k], stamp, reading.p_wr[k])
            self._pressure(self.pub_lower[k], self.msg_lower[k], stamp, reading.p_wl[k])
        self._pressure(self.pub_supply, self.msg_supply, stamp, reading.p_supply)
        self._pressure(self.pub_tank, self.msg_tank, stamp, reading.p_tank)
        for pub, m, a, (ax0, ax1) in zip(self.pub_imu, self.msg_imu, reading.accelerometers, self.imu_axes):
            m.header.stamp = stamp
            setattr(m.linear_acceleration, ax0, float(a[0]))
            setattr(m.linear_acceleration, ax1, float(a[1]))
            # the omega of a planar body: about z on the crane (its plane is x-y), about y on the loader (x-z)
            setattr(m.angular_velocity, "y" if ax1 == "z" else "z", float(a[2]))
            pub.publish(m)
        if self.pub_angles is not None:
            self.msg_angles.header.stamp = stamp
            self.msg_angles.position = self.sim.measured_angles().tolist()
            self.pub_angles.publish(self.msg_angles)
        truth = self.sim.truth()
        js = self.msg_truth
        js.header.stamp = stamp
        js.position = [s.angle for s in truth.sections] + [s.stroke for s in truth.sections]
        js.velocity = [s.rate for s in truth.sections] + [s.stroke_rate for s in truth.sections]
        js.effort = [s.torque for s in truth.sections] + [s.force for s in truth.sections]
        self.pub_truth.publish(js)
        self.msg_power.data = [seconds_of(stamp), float(truth.supply_power),
                               float(truth.supply_energy), float(truth.p_supply)]
        self.pub_power.publish(self.msg_power)
        self.samples_published += 1
        self.last_stamp_ns = stamp.sec * 1_000_000_000 + stamp.nanosec

    @staticmethod
    def _pressure(pub, m: FluidPressure, stamp, value: float) -> None:
        m.header.stamp = stamp
        m.fluid_pressure = float(value)
        pub.publish(m)

    def _make_messages(self) -> None:
        """One message object per publisher, filled in place each sample: rclpy serialises at publish,
        and constructing ~10 messages per 2 ms sample cost more than the simulation itself."""
        var = self.machine.sensors.pressure.noise ** 2

        def fp(frame):
            m = FluidPressure()
            m.header.frame_id, m.variance = frame, var
            return m
        self.msg_raise = [fp(f"{n}/raise") for n in self.names]
        self.msg_lower = [fp(f"{n}/lower") for n in self.names]
        self.msg_supply, self.msg_tank = fp("supply"), fp("tank")
        self.msg_imu = []
        for cfg in self.machine.sensors.accelerometers:
            m = Imu()
            m.header.frame_id = cfg.name
            m.orientation_covariance[0] = -1.0  # no orientation estimate
            for ax in cfg.message_axes:
                i = "xyz".index(ax)
                m.linear_acceleration_covariance[4 * i] = cfg.noise ** 2
            self.msg_imu.append(m)
        self.msg_angles = JointState()
        self.msg_angles.name = [s.joint.angle_name for s in self.machine.sections]
        self.msg_truth = JointState()
        self.msg_truth.name = [s.joint.angle_name for s in self.machine.sections] + [f"{n}_cylinder" for n in self.names]
        self.msg_power = Float64MultiArray()
        self.msg_power.layout.dim = [MultiArrayDimension(label="stamp_s,supply_power_W,supply_energy_J,p_supply_Pa", size=4, stride=4)]

    def publish_diagnostics(self) -> None:
        st = DiagnosticStatus(name="hydrodamp_plant: simulator", hardware_id=self.machine.name)
        problems = []
        if self.timed_out:
            problems.append("no valve command: valves in neutral")
        if self.counts["nan"]:
            problems.append(f"{self.counts['nan']} NaN commands ignored")
        if self.counts["clamped"]:
            problems.append(f"{self.counts['clamped']} commands outside [-1, 1] clamped")
        if self.counts["wrong_length"]:
            problems.append(f"{self.counts['wrong_length']} commands of wrong length ignored")
        st.level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        st.message = "; ".join(problems) if problems else "running"
        st.values = [KeyValue(key="sim_time_s", value=f"{self.sim.time:.3f}"),
                     # every sensor topic carries one message per sample, all stamped alike
                     KeyValue(key="samples_published", value=str(self.samples_published)),
                     KeyValue(key="last_sample_stamp_ns", value=str(self.last_stamp_ns))]
        st.values += [KeyValue(key=k, value=str(v)) for k, v in self.counts.items()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = stamp_of(self.clock_now()) if self.sim_clock else self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(argv: list[str] | None = None) -> int:
    return spin_node(PlantNode, argv)


if __name__ == "__main__":
    raise SystemExit(main())
