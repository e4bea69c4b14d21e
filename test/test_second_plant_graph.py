"""The second plant as a node in the live graph: its node, the estimator and the controller on its
data-sheet description, in real time; a stop after a raise is damped and the boom stays put."""
import time

import numpy as np
import pytest

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import FluidPressure, JointState, Joy
from std_msgs.msg import Float64MultiArray


def stamp_of(m) -> float:
    return m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec


def test_a_stop_on_the_second_plant_is_damped_live_and_the_boom_stays_put(processes, ros_node):
    procs = [processes.node("hydrodamp_second_plant.boom_node", "plant", {"load_kg": 300.0}),
             processes.node("hydrodamp_estimator.estimator_node", "estimator", {"machine": "open_centre_boom"}),
             processes.node("hydrodamp_controller.controller_node", "controller",
                            {"machine": "open_centre_boom", "schedule": "gain_schedule_open_centre_boom",
                             # a loaded 2-core VM delays samples by tens of ms (staleness: test_controller_node)
                             "input_timeout_s": 0.2})]
    cmd, truth, sensor, p_raise, diag = Inbox(), Inbox(), Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 5000)
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 5000)
    ros_node.create_subscription(JointState, "/hydrodamp/joint_states", sensor, 100)
    ros_node.create_subscription(FluidPressure, "/hydrodamp/boom/pressure/raise", p_raise, 100)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    lever = [0.0]
    last = [0.0]

    def play():
        now = time.monotonic()
        if now - last[0] > 0.01:
            j = Joy(axes=[lever[0]])
            j.header.stamp = ros_node.get_clock().now().to_msg()
            joy.publish(j)
            last[0] = now
        return False

    def damping():
        return any(s.name == "hydrodamp_controller: boom" and {kv.key: kv.value for kv in s.values}.get("mode") == "damping"
                   for d in diag for s in d.status)

    assert spin_until(ros_node, lambda: play() or (damping() and len(cmd) > 500), 90.0), \
        "\n".join(processes.log(p)[-1500:] for p in procs)
    assert sensor[-1].name == ["theta"] and 20e5 < p_raise[-1].fluid_pressure < 80e5     # the load on the bore
    start = np.degrees(truth[-1].position[0])
    lever[0] = 1.0
    # on until the boom rose 5 deg (about 1 s): a plant that loses ticks on a loaded machine (it gives
    # a lag of more than ten samples up, as a real-time loop must) rose 2.5 deg in one second once
    spin_until(ros_node, lambda: play() or np.degrees(truth[-1].position[0]) - start > 5.0, 5.0)
    lever[0] = 0.0
    stamp_release = ros_node.get_clock().now().nanoseconds * 1e-9       # the plant stamps on the same clock
    spin_until(ros_node, play, 4.5)
    # on a loaded machine this process reads the 500 Hz topics behind the plant: wait until the
    # plant's samples of 4.5 s after the release have been read, not for 4.5 s of this clock only
    spin_until(ros_node, lambda: play() or (truth and stamp_of(truth[-1]) > stamp_release + 4.5), 30.0)
    for p in procs:
        assert p.poll() is None, processes.log(p)
    stamps = np.array([stamp_of(m) for m in truth])
    angles = np.degrees([m.position[0] for m in truth])
    released = float(np.interp(stamp_release, stamps, angles))
    assert released - start > 4.0                                   # the boom rose
    t = stamps - stamp_release
    after = angles[t >= 0.0]
    t = t[t >= 0.0]
    late = after[t > 2.5]
    assert len(late) > 300 and np.ptp(late) < 0.05                  # it stays put once the stop rang out
    assert abs(late.mean() - released) < 1.0
    u = np.array([m.data[0] for m in cmd[-300:]])
    assert np.all(u == 0.0)                                         # the valve left closed, exactly
    ring = after[(t > 0.0) & (t < 2.0)]
    assert np.ptp(ring) < 3.0
    assert damping()
    for p in procs:
        assert processes.stop(p) == 0, processes.log(p)


def test_the_reset_service_puts_the_boom_back_at_rest_at_its_initial_angle(processes, ros_node):
    """What the live tuner asks between episodes: raised 5 deg by the valve, then reset."""
    from std_srvs.srv import Trigger
    proc = processes.node("hydrodamp_second_plant.boom_node", "plant", {"load_kg": 150.0, "initial_deg": 30.0})
    truth, cmd = Inbox(), ros_node.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 5000)
    assert spin_until(ros_node, lambda: len(truth) > 10, 60.0), processes.log(proc)
    assert np.degrees(truth[-1].position[0]) == pytest.approx(30.0, abs=0.3)

    def raise_valve():
        cmd.publish(Float64MultiArray(data=[1.0]))
        return np.degrees(truth[-1].position[0]) > 35.0
    assert spin_until(ros_node, raise_valve, 10.0), np.degrees(truth[-1].position[0])
    # the valve centred before the reset: a raising command still in flight when the reset ran
    # was obeyed after it, and the boom rose 0.7 deg from its initial angle (seen in a full run)
    cmd.publish(Float64MultiArray(data=[0.0]))
    spin_until(ros_node, lambda: False, 0.3)
    cli = ros_node.create_client(Trigger, "/hydrodamp/sim/reset")
    assert cli.wait_for_service(timeout_sec=5.0)
    fut = cli.call_async(Trigger.Request())
    rclpy.spin_until_future_complete(ros_node, fut, timeout_sec=10.0)
    assert fut.result().success, processes.log(proc)
    spin_until(ros_node, lambda: False, 1.0)          # what was queued before the reset drains
    late = np.degrees([m.position[0] for m in truth[-100:]])
    assert np.all(np.abs(late - 30.0) < 0.3), late[[0, -1]]        # back, and at rest
    assert processes.stop(proc) == 0
