"""The wheel loader as separate node processes, exactly as the crane (issue 8): plant, the loader's
estimator and the controller with the tuned active ride control, driving on the rough road."""
import math
import time

import numpy as np
import pytest

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from sensor_msgs.msg import Imu, JointState, Joy
from std_msgs.msg import Float64, Float64MultiArray


# the three modes: comfort (small gains), transport (2 Hz low-pass, overlap jump, 20x the gain) and
# the cab accelerometer's (I*, lowering balance; this starved graph stalls its inputs for 70-200 ms,
# which took the boom 3-13 deg off before the balance and the second high-pass on I*: README)
@pytest.mark.parametrize("schedule", ["gain_schedule_wheel_loader", "gain_schedule_wheel_loader_transport",
                                      "gain_schedule_wheel_loader_accel"])
def test_the_loader_drives_with_the_boom_held_and_the_controller_damping(processes, ros_node, schedule):
    # simulated time at half the wall clock: four 500 Hz Python processes and this test starve on 2 cores
    procs = [processes.node("hydrodamp_plant.plant_node", "plant", {"machine": "wheel_loader", "clock": "sim", "time_scale": 0.5}),
             # every node on the plant's /clock: the controller checks the samples' stamps against its
             # clock, and a graph on two clocks is refused (its samples look 1.7e9 s old)
             processes.node("hydrodamp_estimator.loader_estimator_node", "estimator",
                            {"machine": "wheel_loader", "use_sim_time": True}),
             processes.node("hydrodamp_controller.controller_node", "controller",
                            {"machine": "wheel_loader", "schedule": schedule, "mode": "open_loop", "use_sim_time": True,
                             "authority": 0.5, "slew_rate": 50.0,
                             # a loaded 2-core VM delays samples by tens of ms (the supervisor's own
                             # staleness paths are tested at 0.1 s in test_controller_node)
                             "input_timeout_s": 0.2, "angle_timeout_s": 0.5})]
    cmd, truth, load, cab, sensor, diag = Inbox(), Inbox(), Inbox(), Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(Float64MultiArray, "/hydrodamp/valve/command", cmd, 1000)
    ros_node.create_subscription(JointState, "/hydrodamp/sim/joint_states", truth, 1000)
    ros_node.create_subscription(JointState, "/hydrodamp/joint_states", sensor, 1000)
    ros_node.create_subscription(Float64, "/hydrodamp/estimator/load_mass", load, 1000)
    ros_node.create_subscription(Imu, "/hydrodamp/cab/imu", cab, 1000)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    last = [0.0]

    def lever_at_zero():
        now = time.monotonic()
        if now - last[0] > 0.02:
            j = Joy(axes=[0.0])
            j.header.stamp = ros_node.get_clock().now().to_msg()
            joy.publish(j)
            last[0] = now
        return False

    def mode(s):
        return {kv.key: kv.value for kv in s.values}.get("mode")

    def damping():
        return any(s.name == "hydrodamp_controller: boom" and mode(s) == "damping" for d in diag for s in d.status)

    # commissioning order: the estimator weighs the load while the valve is closed (open loop, the
    # seed's i_n = 0), then the active ride control is switched on through the parameter service
    def weighed():
        return bool(load) and abs(load[-1].data - 2250.0) < 0.15 * 2250.0

    assert spin_until(ros_node, lambda: lever_at_zero() or weighed(), 90.0), \
        "\n".join(processes.log(p)[-1500:] for p in procs)
    client = ros_node.create_client(SetParameters, "/hydrodamp_controller/set_parameters")
    assert client.wait_for_service(timeout_sec=10.0)
    req = SetParameters.Request(parameters=[Parameter(name="mode", value=ParameterValue(
        type=ParameterType.PARAMETER_STRING, string_value="damping"))])
    fut = client.call_async(req)
    assert spin_until(ros_node, lambda: lever_at_zero() or fut.done(), 10.0) and fut.result().results[0].successful
    assert spin_until(ros_node, lambda: lever_at_zero() or damping(), 30.0)
    n0 = len(cmd)
    spin_until(ros_node, lever_at_zero, 6.0)
    for p in procs:
        assert p.poll() is None, processes.log(p)
    # the machine drives on the road: the cab shakes, vertically (Imu z)
    acc = np.array([m.linear_acceleration.z for m in cab[-1000:]])
    assert acc.std() > 0.3
    assert sensor and sensor[-1].name == ["beta_rel"]
    # the controller works the valve against the road while the boom angle compensator holds the carry angle
    u = np.array([m.data[0] for m in cmd[n0:]])
    assert len(u) > 500 and np.abs(u).max() > 0.03
    beta = np.degrees([m.position[0] for m in truth[-500:]])
    assert np.all(np.abs(beta - 70.0) < 2.5), (beta.min(), beta.max())     # without the hold: 17 deg in 20 s
    # the estimate taken at rest is held while the valve works (seed 9.2: re-estimated at i_n = 0 only)
    assert load[-1].data == pytest.approx(2250.0, rel=0.15)
    # damping, not passing through (a loaded 2-core machine may starve an input for a moment)
    statuses = [s for d in diag[-4:] for s in d.status if s.name == "hydrodamp_controller: boom"]
    assert sum(mode(s) == "damping" for s in statuses) >= len(statuses) / 2, sorted({s.message for d in diag for s in d.status if s.name == "hydrodamp_controller: boom"})
    for p in procs:
        assert processes.stop(p) == 0, processes.log(p)
    assert math.isfinite(u.mean())
