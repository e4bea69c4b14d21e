"""The estimator node in its own process: synthetic samples, bad input, staleness (the graph with the
plant: test/test_crane_graph.py)."""
import math
import time

import pytest

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import FluidPressure, Imu, JointState

SECTIONS = ("main_boom", "outer_boom")
TOPICS = [f"/hydrodamp/{s}/pressure/{side}" for side in ("raise", "lower") for s in SECTIONS]



def est_diag(diag):
    return [d.status[0] for d in diag if d.status and d.status[0].name.startswith("hydrodamp_estimator")]


def test_bad_input_marks_the_estimate_invalid_and_recovers(processes, ros_node):
    proc = processes.node("hydrodamp_estimator.estimator_node", "estimator", {"stale_timeout_s": 0.2})
    pubs = [ros_node.create_publisher(FluidPressure, t, 10) for t in TOPICS]
    js, imu, diag = Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(JointState, "/hydrodamp/estimator/joint_states", js, 100)
    ros_node.create_subscription(Imu, "/hydrodamp/estimator/outer_boom_tip/imu", imu, 100)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    k = [0]

    def send(values, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            k[0] += 1
            stamp = Time(sec=k[0] // 500, nanosec=(k[0] % 500) * 2_000_000)
            for pub, v in zip(pubs, values):
                m = FluidPressure(fluid_pressure=float(v))
                m.header.stamp = stamp
                pub.publish(m)
            rclpy.spin_once(ros_node, timeout_sec=0.005)

    def send_until(values, predicate, at_least: float, timeout: float = 6.0) -> bool:
        """Publish for at least ``at_least`` s, then until ``predicate`` holds: the node may work
        through a backlog of samples on a loaded machine before its diagnostics catch up."""
        send(values, at_least)
        end = time.monotonic() + timeout
        while not predicate() and time.monotonic() < end:
            send(values, 0.1)
        return predicate()

    ok = [2e4, 1e4, 3e4, 1e4]
    deadline = time.monotonic() + 30
    while not js and time.monotonic() < deadline:
        send(ok, 0.2)
    assert js, processes.log(proc)
    # valid after good samples (a loaded machine may have starved the node for a moment: its next
    # diagnostics, not the one in flight, must say valid)
    assert send_until(ok, lambda: bool(est_diag(diag)) and est_diag(diag)[-1].message == "valid", 1.5), \
        [s.message for s in est_diag(diag)[-3:]]
    held = list(js[-1].position)
    assert all(math.isfinite(x) for x in held)

    n_js = len(js)
    def nan_seen():
        return any("invalid pressure" in s.message and TOPICS[1] in s.message for s in est_diag(diag)[-2:])
    assert send_until([2e4, float("nan"), 3e4, 1e4], nan_seen, 1.2), [s.message for s in est_diag(diag)]  # a NaN
    assert len(js) > n_js and all(math.isfinite(x) for m in js[n_js:] for x in m.position)
    assert imu[-1].linear_acceleration_covariance[0] == -1.0   # flagged invalid in the message
    assert js[-1].position[0] == pytest.approx(held[0], abs=1e-3)  # last valid state held

    def names(topic):
        return lambda: "invalid pressure" in est_diag(diag)[-1].message and topic in est_diag(diag)[-1].message

    assert send_until([2e4, 1e4, 600e5, 1e4], names(TOPICS[2]), 1.2), est_diag(diag)[-1].message   # out of 0-500 bar

    assert send_until(ok, lambda: est_diag(diag)[-1].message == "valid", 1.3), est_diag(diag)[-1].message  # recovers
    assert imu[-1].linear_acceleration_covariance[0] == 0.0

    spin_until(ros_node, lambda: est_diag(diag) and "stale" in est_diag(diag)[-1].message, 3.0)
    assert "stale" in est_diag(diag)[-1].message
    assert processes.stop(proc) == 0
