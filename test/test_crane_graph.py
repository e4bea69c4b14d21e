"""The crane's chain as separate processes of different packages: plant -> estimator, and plant,
estimator and controller in closed loop."""
import time

import pytest

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Float64MultiArray


def ctl_status(diag, section="outer_boom"):
    return [s for d in diag for s in d.status if s.name == f"hydrodamp_controller: {section}"]


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_estimator_follows_the_simulated_crane(processes, ros_node):
    """Plant, estimator and operator as separate processes in lockstep (the plant steps a sample only
    once the estimator has answered the last; every node on /clock): every sample is estimated, none
    stepped over, so the node's estimate of the boom's travel is as good as the core's in-process
    (test_h9_stroke.py). The operator plays seed 7.4's raise and stop."""
    plant = processes.node("hydrodamp_plant.plant_node", "plant",
                           {"operator_passthrough": True, "clock": "sim", "lockstep": True, "lockstep_estimator": True,
                            "initial_deg": "[45.0,105.0]", "load_kg": 0.0})
    est = processes.node("hydrodamp_estimator.estimator_node", "estimator", {"command_source": "joy", "use_sim_time": True})
    truth, js, diag = Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 1000)
    ros_node.create_subscription(JointState, "/hydrodamp/estimator/joint_states", js, 1000)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 50)
    assert spin_until(ros_node, lambda: truth and js, 40.0), processes.log(plant) + processes.log(est)
    x0_true, x0_est = truth[-1].position[3], js[-1].position[1]
    op = processes.node("hydrodamp_plant.operator_node", "operator",
                        {"profile": "seed_7_4_stop_after_raise", "use_sim_time": True, "min_subscribers": 2})
    assert spin_until(ros_node, lambda: op.poll() is not None, 120.0), processes.log(op)
    assert op.returncode == 0, processes.log(op)
    spin_until(ros_node, lambda: False, 1.0)
    travel_true = truth[-1].position[3] - x0_true
    travel_est = js[-1].position[1] - x0_est
    assert travel_true > 0.05, (travel_true, travel_est)    # the boom really rose
    assert travel_est == pytest.approx(travel_true, rel=0.1)
    assert js[-1].name[1] == "outer_boom_cylinder"
    stats = [{kv.key: kv.value for kv in d.status[0].values} for d in diag
             if d.status and d.status[0].name.startswith("hydrodamp_estimator")]
    assert stats and int(stats[-1]["samples"]) > 1500 and int(stats[-1]["missed"]) == 0, stats[-1]
    assert processes.stop(est) == 0, processes.log(est)
    assert processes.stop(plant) == 0, processes.log(plant)


def test_closed_loop_moves_the_simulated_boom(processes, ros_node):
    """Plant, estimator and controller as separate processes: the lever reaches the valve through the
    controller (damping on), the boom rises, and the controller is damping, not falling back."""
    plant = processes.node("hydrodamp_plant.plant_node", "plant")
    est = processes.node("hydrodamp_estimator.estimator_node", "estimator")
    # three 500 Hz Python nodes and this test share two cores: a sample can wait ~70 ms, so the
    # staleness timeout is the loaded-VM one here (the supervisor paths are tested above at 0.1 s)
    ctl = processes.node("hydrodamp_controller.controller_node", "controller",
                         {"input_timeout_s": 0.3, "load_timeout_s": 3.0, "angle_timeout_s": 1.0})
    truth, cmd, diag = Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 10)
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 10)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    logs = lambda: processes.log(plant) + processes.log(est) + processes.log(ctl)  # noqa: E731
    assert spin_until(ros_node, lambda: truth and cmd, 40.0), logs()
    # damping once the estimator's load estimate flows (a fresh clone compiles the estimator first)
    assert spin_until(ros_node, lambda: ctl_status(diag) and values(ctl_status(diag)[-1])["mode"] == "damping", 90.0), \
        (ctl_status(diag)[-1].message if ctl_status(diag) else "no controller diagnostics", logs())

    def push(value, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            m = Joy(axes=[0.0, value])
            m.header.stamp = ros_node.get_clock().now().to_msg()
            joy.publish(m)
            rclpy.spin_once(ros_node, timeout_sec=0.01)
    push(0.0, 1.5)
    x0 = truth[-1].position[3]
    end = time.monotonic() + 8.0
    while truth[-1].position[3] - x0 < 0.05 and time.monotonic() < end:
        push(0.8, 0.1)
    assert truth[-1].position[3] - x0 >= 0.05, logs()
    push(0.0, 1.0)
    st = ctl_status(diag)[-1]
    assert values(st)["mode"] in ("damping", "recovering"), (st.message, logs())
    for p in (ctl, est, plant):
        assert processes.stop(p) == 0, processes.log(p)
