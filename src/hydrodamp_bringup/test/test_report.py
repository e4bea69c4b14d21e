"""The report's figures from a bag, against synthetic episodes with known answers: a simulator's bag
(truth angles, supply energy) and a machine's (angle sensors, accelerometer, pressures only)."""
import math

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hydrodamp_bags.writer import BagWriter
from hydrodamp_bringup.report import (
    BagSignals,
    Series,
    compare,
    main,
    read_bag,
    segment_figures,
    segments,
    table,
)
from hydrodamp_common.config_files import config_dir
from hydrodamp_common.description import load_machine
from hydrodamp_common.errors import ConfigError

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
A, TAU, F = 1.0, 0.3, 3.0          # deg, s, Hz: the ringing after the release
CRANE = load_machine(config_dir() / "crane.yaml")


def psi_of(t, amplitude=A):
    """Lever 1 from t = 1 s to 3 s: a 10 deg/s ramp, then ringing A e^-t/tau sin(2 pi f t) about 80 deg."""
    if t < 1.0:
        return 60.0
    if t < 3.0:
        return 60.0 + 10.0 * (t - 1.0)
    s = t - 3.0
    return 80.0 + amplitude * math.exp(-s / TAU) * math.sin(2 * math.pi * F * s)


def header(ns):
    return T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9), frame_id="")


def make(path, name, machine_bag=False, amplitude=A):
    """6 s at 500 Hz. A simulator's bag has the truth angles and the supply energy; a machine's the
    angle sensors, the tip IMU (the angle's tangential acceleration, as a boom-mounted sensor reads
    it) and both workport pressures."""
    bag = path / name
    w = BagWriter(bag)
    angles = "/hydrodamp/joint_states" if machine_bag else "/hydrodamp/sim/joint_states"
    topics = [(angles, "sensor_msgs/msg/JointState"), ("/hydrodamp/outer_boom/pressure/raise", "sensor_msgs/msg/FluidPressure"),
              ("/hydrodamp/outer_boom/pressure/lower", "sensor_msgs/msg/FluidPressure"),
              ("/hydrodamp/operator/joy", "sensor_msgs/msg/Joy")]
    topics.append(("/hydrodamp/outer_boom_tip/imu", "sensor_msgs/msg/Imu") if machine_bag
                  else ("/hydrodamp/sim/supply_power", "std_msgs/msg/Float64MultiArray"))
    for topic, typ in topics:
        w.add_topic(topic, typ)
    t0 = 1000.0
    for i in range(3000):
        t = i * 0.002
        ns = int(round((t0 + t) * 1e9))
        hdr = header(ns)
        psi = psi_of(t, amplitude)
        js = T["sensor_msgs/msg/JointState"](header=hdr, name=["theta", "psi"], position=np.array([0.7, math.radians(psi)]),
                                             velocity=np.zeros(2), effort=np.zeros(2))
        w.write(angles, ns, bytes(TS.serialize_cdr(js, js.__msgtype__)))
        ringing = psi - (80.0 if t >= 3.0 else psi)          # the raise pressure rings with the boom, 1 bar/deg
        for side, p in (("raise", 100e5 + 1e5 * ringing), ("lower", 20e5)):
            fp = T["sensor_msgs/msg/FluidPressure"](header=hdr, fluid_pressure=p, variance=0.0)
            w.write(f"/hydrodamp/outer_boom/pressure/{side}", ns, bytes(TS.serialize_cdr(fp, fp.__msgtype__)))
        if machine_bag:
            # tangential acceleration at 4.3 m of the ringing: r * d2(psi)/dt2
            acc = 0.0 if t < 3.0 else 4.3 * math.radians(amplitude) * (2 * math.pi * F) ** 2 * \
                math.exp(-(t - 3.0) / TAU) * -math.sin(2 * math.pi * F * (t - 3.0))
            v3 = T["geometry_msgs/msg/Vector3"]
            q = T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)
            imu = T["sensor_msgs/msg/Imu"](header=hdr, orientation=q, orientation_covariance=np.zeros(9),
                                           angular_velocity=v3(x=0.0, y=0.0, z=0.0), angular_velocity_covariance=np.zeros(9),
                                           linear_acceleration=v3(x=9.81, y=acc, z=0.0),
                                           linear_acceleration_covariance=np.zeros(9))
            w.write("/hydrodamp/outer_boom_tip/imu", ns, bytes(TS.serialize_cdr(imu, imu.__msgtype__)))
        else:
            layout = T["std_msgs/msg/MultiArrayLayout"](dim=[], data_offset=0)
            pw = T["std_msgs/msg/Float64MultiArray"](layout=layout, data=np.array([t0 + t, 5000.0, 5000.0 * t, 100e5]))
            w.write("/hydrodamp/sim/supply_power", ns, bytes(TS.serialize_cdr(pw, pw.__msgtype__)))
        if i % 5 == 0:
            lever = 1.0 if 1.0 <= t < 3.0 else 0.0
            joy = T["sensor_msgs/msg/Joy"](header=hdr, axes=np.array([0.0, lever], dtype=np.float32),
                                           buttons=np.array([], dtype=np.int32))
            w.write("/hydrodamp/operator/joy", ns, bytes(TS.serialize_cdr(joy, joy.__msgtype__)))
    w.close()
    return bag


def test_the_lever_cuts_a_motion_and_the_stop_after_it(tmp_path):
    sig = read_bag(make(tmp_path, "sim"), CRANE)
    segs = segments(sig)
    assert [s.kind for s in segs] == ["motion", "stop"] and segs[0].direction == "raise"
    assert segs[0].t0 == pytest.approx(1001.0, abs=0.011) and segs[0].t1 == pytest.approx(1003.0, abs=0.011)
    assert segs[1].t1 - segs[1].t0 == pytest.approx(2.5, abs=1e-9)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_a_stop_that_coasts_onto_its_final_angle_does_not_overshoot(direction):
    """After the release the boom coasts 0.3 deg on to its final angle: that travel is not
    overshoot; a swing 0.1 deg beyond the final angle, in the motion's direction, is."""
    t = np.arange(0.0, 4.0, 0.002)
    lever = Series(t, np.where(t < 1.0, direction, 0.0))
    after = np.clip(t - 1.0, 0.0, None)
    coast = direction * np.where(t < 1.0, 10.0 * t, 10.0 + 0.3 * (1.0 - np.exp(-after / 0.02)))
    swing = coast + direction * 0.1 * np.exp(-after / 3.0) * np.sin(2 * np.pi * 3.0 * after)
    for angle, want in ((coast, 0.0), (swing, 0.1)):
        sig = BagSignals("b", "outer_boom", lever, None, None, None, Series(t, angle), "simulator truth")
        stop = segments(sig)[1]
        assert stop.kind == "stop" and stop.direction == ("raise" if direction > 0 else "lower")
        assert segment_figures(sig, stop)["overshoot_deg"] == pytest.approx(want, abs=0.02)


def test_figures_of_a_known_episode(tmp_path):
    sig = read_bag(make(tmp_path, "sim"), CRANE)
    assert sig.angle_source == "simulator truth"
    motion, stop = segments(sig, stop_window_s=3.0)
    f = segment_figures(sig, motion)
    assert f["J_psi"] < 0.01                                 # a clean ramp: nothing about psi_D
    assert f["energy_kJ"] == pytest.approx(5.0 * 2.0, rel=0.01)   # 5 kW over the 2 s motion
    g = segment_figures(sig, stop)
    assert g["overshoot_deg"] == pytest.approx(A * math.exp(-0.25 / F / TAU), rel=0.05)   # first peak
    settle = TAU * math.log(A / 0.2)                         # envelope into the 0.2 deg band
    assert g["settling_s"] == pytest.approx(settle, abs=1 / F / 2)
    # J_psi over the settling: the area under |ringing| (psi_D is the lowest-order fit meeting both
    # ends, a nearly flat line here, tilted a little by the first swings: hence 20 %)
    s = np.linspace(0, 3.0, 300001)
    ring = np.abs(A * np.exp(-s / TAU) * np.sin(2 * np.pi * F * s))
    assert g["J_psi"] == pytest.approx(np.trapezoid(ring, s), rel=0.2)
    # the raise workport follows the angle by 1 bar/deg: its vibration is the ringing's, in bar s
    assert g["pressure_vibration_bar_s"] == pytest.approx(np.trapezoid(ring, s), rel=0.2)
    assert "1: motion (raise)" in table([sig]) and "2: stop (raise)" in table([sig])


def test_a_machine_bag_needs_no_simulator_truth(tmp_path):
    sig = read_bag(make(tmp_path, "machine", machine_bag=True), CRANE)
    assert sig.angle_source == "angle sensors" and sig.energy is None
    stop = segments(sig, stop_window_s=3.0)[1]
    f = segment_figures(sig, stop)
    # the tip's tangential acceleration of the ringing, integrated: r (2 pi f)^2 A_rad times the
    # area under the envelope, 2/pi of it for |sin| (within 10 %: the first quarter cycle and the HP)
    expected = 4.3 * math.radians(A) * (2 * math.pi * F) ** 2 * TAU * (2 / math.pi)
    assert f["accel_vibration_m_s"] == pytest.approx(expected, rel=0.1)
    assert math.isnan(f.get("energy_kJ", math.nan))


def test_two_bags_side_by_side(tmp_path):
    before = read_bag(make(tmp_path, "before", machine_bag=True), CRANE)
    after = read_bag(make(tmp_path, "after", machine_bag=True, amplitude=A / 2), CRANE)
    text = compare(before, after, stop_window_s=3.0)
    row = next(r for r in text.splitlines() if r.startswith("| 2: stop") and "tip vibration" in r)
    assert row.endswith("| +50 % |")                        # half the ringing: half the vibration


def test_bad_input_gives_a_clear_error(tmp_path, capsys):
    with pytest.raises(ConfigError, match="no such bag directory"):
        read_bag(tmp_path / "nothing", CRANE)
    bag = tmp_path / "no_lever"
    w = BagWriter(bag)
    w.add_topic("/hydrodamp/outer_boom/pressure/raise", "sensor_msgs/msg/FluidPressure")
    fp = T["sensor_msgs/msg/FluidPressure"](header=header(10**9), fluid_pressure=1e5, variance=0.0)
    w.write("/hydrodamp/outer_boom/pressure/raise", 10**9, bytes(TS.serialize_cdr(fp, fp.__msgtype__)))
    w.close()
    with pytest.raises(ConfigError, match="has no /hydrodamp/operator/joy messages"):
        read_bag(bag, CRANE)
    with pytest.raises(ConfigError, match="not a section of"):
        read_bag(make(tmp_path, "x"), CRANE, "stick")
    assert main([str(tmp_path / "nothing"), "--out", str(tmp_path / "r")]) == 2
    assert "no such bag directory" in capsys.readouterr().err
    assert main([str(make(tmp_path, "y")), "--compare", "--out", str(tmp_path / "r2")]) == 2
