"""The report's figures from a bag, against a synthetic episode with known answers."""
import math

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hydrodamp_bringup.bag_writer import BagWriter
from hydrodamp_bringup.report import figures, read_episode, reference_of, table

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types
A, TAU, F = 1.0, 0.3, 3.0          # deg, s, Hz: the ringing after the release


def psi_of(t):
    """Lever 1 from t = 1 s to 3 s: a 10 deg/s ramp, then ringing A e^-t/tau sin(2 pi f t) about 80 deg."""
    if t < 1.0:
        return 60.0
    if t < 3.0:
        return 60.0 + 10.0 * (t - 1.0)
    s = t - 3.0
    return 80.0 + A * math.exp(-s / TAU) * math.sin(2 * math.pi * F * s)


def make(path, name):
    bag = path / name
    w = BagWriter(bag)
    for topic, typ in (("/hydrodamp/sim/joint_states", "sensor_msgs/msg/JointState"),
                       ("/hydrodamp/outer_boom/pressure/raise", "sensor_msgs/msg/FluidPressure"),
                       ("/hydrodamp/sim/supply_power", "std_msgs/msg/Float64MultiArray"),
                       ("/hydrodamp/operator/joy", "sensor_msgs/msg/Joy")):
        w.add_topic(topic, typ)
    t0 = 1000.0
    for i in range(3000):                                  # 6 s at 500 Hz
        t = i * 0.002
        ns = int(round((t0 + t) * 1e9))
        hdr = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9), frame_id="")
        js = T["sensor_msgs/msg/JointState"](header=hdr, name=["theta", "psi"],
                                             position=np.array([0.7, math.radians(psi_of(t))]),
                                             velocity=np.zeros(2), effort=np.zeros(2))
        w.write("/hydrodamp/sim/joint_states", ns, bytes(TS.serialize_cdr(js, js.__msgtype__)))
        fp = T["sensor_msgs/msg/FluidPressure"](header=hdr, fluid_pressure=100e5, variance=0.0)
        w.write("/hydrodamp/outer_boom/pressure/raise", ns, bytes(TS.serialize_cdr(fp, fp.__msgtype__)))
        layout = T["std_msgs/msg/MultiArrayLayout"](dim=[], data_offset=0)
        pw = T["std_msgs/msg/Float64MultiArray"](layout=layout, data=np.array([t0 + t, 5000.0, 5000.0 * t, 100e5]))
        w.write("/hydrodamp/sim/supply_power", ns, bytes(TS.serialize_cdr(pw, pw.__msgtype__)))
        if i % 5 == 0:
            lever = 1.0 if 1.0 <= t < 3.0 else 0.0
            joy = T["sensor_msgs/msg/Joy"](header=hdr, axes=np.array([0.0, lever], dtype=np.float32),
                                           buttons=np.array([], dtype=np.int32))
            w.write("/hydrodamp/operator/joy", ns, bytes(TS.serialize_cdr(joy, joy.__msgtype__)))
    w.close()
    return read_episode(bag)


def test_figures_of_a_known_episode(tmp_path):
    raise_ep = make(tmp_path, "raise_open_loop")
    assert raise_ep.t_release == pytest.approx(2.0, abs=0.011)
    f = figures(raise_ep, reference_of(raise_ep))
    assert f["J_psi"] < 0.01                                 # a clean ramp: nothing about psi_D
    assert f["overshoot_deg"] == pytest.approx(A * math.exp(-0.25 / F / TAU), rel=0.05)   # first peak
    settle = TAU * math.log(A / 0.2)                         # envelope into the 0.2 deg band
    assert f["settling_s"] == pytest.approx(settle, abs=1 / F / 2)
    assert f["energy_kJ"] == pytest.approx(5.0 * 5.0, rel=0.01)   # 5 kW from the step to the end
    stop_ep = make(tmp_path, "stop_open_loop")
    g = figures(stop_ep, reference_of(stop_ep))
    # J_psi over the settling: the area under |ringing| (psi_D is the lowest-order fit meeting both
    # ends, a nearly flat line here, tilted a little by the first swings: hence 20 %)
    s = np.linspace(0, 3.0, 300001)
    ref = np.trapezoid(np.abs(A * np.exp(-s / TAU) * np.sin(2 * np.pi * F * s)), s)
    assert g["J_psi"] == pytest.approx(ref, rel=0.2)
    text = table([raise_ep, stop_ep])
    assert "raise_open_loop" in text and "stop_open_loop" in text
