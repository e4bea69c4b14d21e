"""Record the simulator running an operator profile open loop into a bag, in-process, as the suite would.

The bag holds what the recorder writes from a running plant node in open loop: every sensor topic
(workport, supply and tank pressures, the accelerometers, the angle sensors where the description
has them) and the simulator's truth on ``/hydrodamp/sim/...``, the lever on
``/hydrodamp/operator/joy`` and the valve current on ``/hydrodamp/valve/command``, stamped with the
simulated time from 0. No DDS: messages are serialised with the Jazzy typestore, so a bag of a
machine nobody has (a perturbed description: ``bench/calibration.py``) takes a second to make.

    python -m hydrodamp_bringup.simulated_bag --machine excavator --cycle excavator_stop_after_lower --out bag
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hydrodamp_bags.writer import TYPESTORE, BagWriter
from hydrodamp_common import cli
from hydrodamp_common.config_files import config_dir, resolve_config
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError
from hydrodamp_common.operator_profile import OperatorProfile, load_profiles
from hydrodamp_common.topics import IMU as IMU_TOPIC
from hydrodamp_common.topics import (
    JOINT_STATES,
    OPERATOR_JOY,
    PRESSURE_LOWER,
    PRESSURE_RAISE,
    SIM_JOINT_STATES,
    SUPPLY_PRESSURE,
    TANK_PRESSURE,
    VALVE_COMMAND,
)
from hydrodamp_plant.simulator import make_simulator

JOY_PERIOD = 10          # samples between lever messages (the operator node's 50 Hz)


def record(machine, profile: OperatorProfile, path: str | Path, seed: int = 7, noise: bool = True,
           dt: float = 0.002, plant=None) -> int:
    """Write ``profile`` on ``machine`` (its load as given) to a new bag directory; returns the
    number of messages. The valve current applied over a sample is logged at the sample's start,
    the readings at its end (as the plant node answers a command with the next sample).

    ``plant``: another simulator to record instead of the description's (the second plant, which
    the description only names the topics of), stepped and read as the suite's; its angle sensors
    in its reading's ``angles``."""
    T = TYPESTORE.types
    FP, IMU, JS, JOY = (T[n] for n in ("sensor_msgs/msg/FluidPressure", "sensor_msgs/msg/Imu",
                                       "sensor_msgs/msg/JointState", "sensor_msgs/msg/Joy"))
    ARR, DIM, LAY = T["std_msgs/msg/Float64MultiArray"], T["std_msgs/msg/MultiArrayDimension"], T["std_msgs/msg/MultiArrayLayout"]
    HDR, TIME = T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
    V3, Q4 = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    names = machine.section_names
    angle_names = [s.joint.angle_name for s in machine.sections]
    has_angles = any(getattr(machine.sensors, a, None) is not None for a in ("angles", "boom_angle"))
    var = machine.sensors.pressure.noise ** 2
    sim = plant or make_simulator(machine, seed=seed, noise=noise, initial_angles=profile.initial_angles or None)
    w = BagWriter(path)
    topics = {}

    def topic(name, msgtype):
        if name not in topics:
            w.add_topic(name, msgtype)
            topics[name] = msgtype
        return name

    def put(name, msg, t_ns):
        w.write(name, t_ns, bytes(TYPESTORE.serialize_cdr(msg, topics[name])))

    for k, n in enumerate(names):
        topic(PRESSURE_RAISE.name(section=n), FP.__msgtype__)
        topic(PRESSURE_LOWER.name(section=n), FP.__msgtype__)
    for t_name in (SUPPLY_PRESSURE.pattern, TANK_PRESSURE.pattern):
        topic(t_name, FP.__msgtype__)
    for a in machine.sensors.accelerometers:
        topic(IMU_TOPIC.name(accelerometer=a.name), IMU.__msgtype__)
    if has_angles:
        topic(JOINT_STATES.pattern, JS.__msgtype__)
    topic(SIM_JOINT_STATES.pattern, JS.__msgtype__)
    topic(VALVE_COMMAND.pattern, ARR.__msgtype__)
    topic(OPERATOR_JOY.pattern, JOY.__msgtype__)
    layout = LAY(dim=[DIM(label="sections", size=len(names), stride=len(names))], data_offset=0)
    cov0 = np.zeros(9)
    count = 0
    for i in range(int(round(profile.duration / dt))):
        t0_ns = int(round(i * dt * 1e9))
        lever = profile.command(i * dt, names)
        if i % JOY_PERIOD == 0:
            hdr = HDR(stamp=TIME(sec=t0_ns // 10**9, nanosec=t0_ns % 10**9), frame_id="")
            put(OPERATOR_JOY.pattern, JOY(header=hdr, axes=lever.astype(np.float32),
                                               buttons=np.zeros(0, np.int32)), t0_ns)
            count += 1
        put(VALVE_COMMAND.pattern, ARR(layout=layout, data=np.asarray(lever, float)), t0_ns)
        sim.step(lever, dt)
        t_ns = int(round(sim.time * 1e9))
        hdr = HDR(stamp=TIME(sec=t_ns // 10**9, nanosec=t_ns % 10**9), frame_id="")
        rd = sim.read_sensors()
        for k, n in enumerate(names):
            put(PRESSURE_RAISE.name(section=n), FP(header=hdr, fluid_pressure=float(rd.p_wr[k]), variance=var), t_ns)
            put(PRESSURE_LOWER.name(section=n), FP(header=hdr, fluid_pressure=float(rd.p_wl[k]), variance=var), t_ns)
        put(SUPPLY_PRESSURE.pattern, FP(header=hdr, fluid_pressure=float(rd.p_supply), variance=var), t_ns)
        put(TANK_PRESSURE.pattern, FP(header=hdr, fluid_pressure=float(rd.p_tank), variance=var), t_ns)
        for a, acc in zip(machine.sensors.accelerometers, rd.accelerometers):
            lin = {"x": 0.0, "y": 0.0, "z": 0.0}
            lin[a.message_axes[0]], lin[a.message_axes[1]] = float(acc[0]), float(acc[1])
            ang = {"x": 0.0, "y": 0.0, "z": 0.0}
            ang["y" if a.message_axes[1] == "z" else "z"] = float(acc[2])
            put(IMU_TOPIC.name(accelerometer=a.name), IMU(header=hdr, orientation=Q4(x=0.0, y=0.0, z=0.0, w=1.0),
                                                 orientation_covariance=np.array([-1.0, *cov0[1:]]),
                                                 angular_velocity=V3(**ang), angular_velocity_covariance=cov0,
                                                 linear_acceleration=V3(**lin), linear_acceleration_covariance=cov0), t_ns)
        if has_angles:
            measured = sim.measured_angles() if plant is None else np.asarray(rd.angles, float)
            put(JOINT_STATES.pattern, JS(header=hdr, name=angle_names, position=measured,
                                              velocity=np.zeros(0), effort=np.zeros(0)), t_ns)
        tr = sim.truth()
        put(SIM_JOINT_STATES.pattern,
            JS(header=hdr, name=angle_names + [f"{n}_cylinder" for n in names],
               position=np.array([s.angle for s in tr.sections] + [s.stroke for s in tr.sections]),
               velocity=np.array([s.rate for s in tr.sections] + [s.stroke_rate for s in tr.sections]),
               effort=np.zeros(0)), t_ns)
        count += 5 + 2 * len(names) + len(machine.sensors.accelerometers) + int(has_angles)
    w.close()
    return count


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("python -m hydrodamp_bringup.simulated_bag", __doc__)
    ap.add_argument("--machine", default="crane", help="machine description: a name in config/ or a path")
    ap.add_argument("--cycle", required=True, help="operator profile of config/cycles.yaml")
    ap.add_argument("--load-kg", type=float, default=math.nan, help="load (default: the cycle's, else the description's)")
    ap.add_argument("--seed", type=int, default=7, help="sensor noise seed")
    ap.add_argument("--out", required=True, help="the new bag directory")
    a = ap.parse_args(argv)

    def body() -> int:
        machine = load_machine(resolve_config(a.machine))
        profiles = load_profiles(config_dir() / "cycles.yaml")
        if a.cycle not in profiles:
            raise ConfigError("--cycle", a.cycle, f"not in cycles.yaml ({', '.join(sorted(profiles))})")
        prof = profiles[a.cycle]
        prof.check_against(machine)
        load = a.load_kg if math.isfinite(a.load_kg) else prof.load
        if load is not None:
            machine = machine.with_load(load)
        n = record(machine, prof, Path(a.out), a.seed)
        print(f"{a.out}: {n} messages, {prof.duration:g} s of {machine.name} running {a.cycle}")
        return 0
    return cli.run("simulated_bag", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
