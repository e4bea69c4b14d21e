"""The plant node in its own process: topic contract, rates, reset service, bad commands, timeout."""
import itertools
import math
import time

import pytest

from conftest import spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import FluidPressure, Imu, JointState, Joy
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger


class Inbox:
    def __init__(self):
        self.msgs = []
        self.times = []

    def __call__(self, msg):
        self.msgs.append(msg)
        self.times.append(time.monotonic())


def subscribe(node, typ, topic):
    box = Inbox()
    node.create_subscription(typ, topic, box, 50)
    return box


def test_plant_node_publishes_the_contract_and_takes_commands(processes, ros_node):
    proc = processes.node("hydrodamp_plant.plant_node", "plant", {"load_kg": 500.0})
    raise_ = subscribe(ros_node, FluidPressure, "/hydrodamp/outer_boom/pressure/raise")
    lower = subscribe(ros_node, FluidPressure, "/hydrodamp/outer_boom/pressure/lower")
    supply = subscribe(ros_node, FluidPressure, "/hydrodamp/supply/pressure")
    tank = subscribe(ros_node, FluidPressure, "/hydrodamp/tank/pressure")
    main_r = subscribe(ros_node, FluidPressure, "/hydrodamp/main_boom/pressure/raise")
    imu = subscribe(ros_node, Imu, "/hydrodamp/outer_boom_tip/imu")
    truth = subscribe(ros_node, JointState, "/hydrodamp/sim/joint_states")
    diag = subscribe(ros_node, DiagnosticArray, "/diagnostics")
    assert spin_until(ros_node, lambda: len(truth.msgs) > 0 and len(raise_.msgs) > 0, 30.0), processes.log(proc)

    # rate: one 2 ms step per tick, so simulated time keeps pace with the node's wall clock
    def sim_time(d):
        return float({kv.key: kv.value for kv in d.status[0].values}["sim_time_s"])

    def wall(d):
        return d.header.stamp.sec + d.header.stamp.nanosec * 1e-9
    assert spin_until(ros_node, lambda: len(diag.msgs) >= 4, 10.0)
    d0, d1 = diag.msgs[1], diag.msgs[-1]
    ratio = (sim_time(d1) - sim_time(d0)) / (wall(d1) - wall(d0))
    assert 0.8 < ratio < 1.05, ratio
    for box in (lower, supply, tank, main_r, imu):
        assert box.msgs, "a contract topic is silent"

    # one sample's pressures share one stamp; values in Pa inside the 0-500 bar sensor range
    stamps_r = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in raise_.msgs[-50:]}
    stamps_l = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in lower.msgs[-50:]}
    assert len(stamps_r & stamps_l) > 40
    # valve in neutral: the counterbalance valves isolate the hoses (seed case 3B), which sit near tank
    # pressure, while the open centre passes the supply flow to tank at a few bar
    for box in (raise_, lower, main_r, tank):
        assert all(-1e3 <= m.fluid_pressure < 5e5 for m in box.msgs[-20:])
    assert all(2e5 < m.fluid_pressure < 30e5 for m in supply.msgs[-20:])
    js = truth.msgs[-1]
    assert js.name[:2] == ["theta", "psi"]
    assert js.position[1] == pytest.approx(math.radians(90), abs=math.radians(1))
    a = imu.msgs[-1].linear_acceleration
    assert math.hypot(a.x, a.y) == pytest.approx(9.81, abs=0.5)  # at rest it reads gravity

    # a valve command raises the outer boom
    cmd_pub = ros_node.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)
    psi0 = truth.msgs[-1].position[1]

    def push(values, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            cmd_pub.publish(Float64MultiArray(data=values))
            rclpy.spin_once(ros_node, timeout_sec=0.01)
    push([0.0, 1.0], 1.5)
    assert truth.msgs[-1].position[1] > psi0 + math.radians(5)

    # out of range: clamped and reported; NaN: ignored and reported
    push([0.0, 3.0], 0.3)
    push([float("nan"), 0.0], 0.3)
    push([0.0, 0.0], 0.2)
    n_diag = len(diag.msgs)
    assert spin_until(ros_node, lambda: len(diag.msgs) > n_diag, 3.0)
    st = diag.msgs[-1].status[0]
    assert "clamped" in st.message and "NaN" in st.message
    values = {kv.key: kv.value for kv in st.values}
    assert int(values["clamped"]) > 0 and int(values["nan"]) > 0

    # command timeout: without commands the valve returns to neutral and the boom stops
    psi_a = truth.msgs[-1].position[1]
    spin_until(ros_node, lambda: False, 1.0)
    psi_b = truth.msgs[-1].position[1]
    assert abs(psi_b - psi_a) < math.radians(0.5)
    n_diag = len(diag.msgs)
    assert spin_until(ros_node, lambda: len(diag.msgs) > n_diag, 3.0)
    assert "no valve command" in diag.msgs[-1].status[0].message

    # reset restores the configured initial state
    cli = ros_node.create_client(Trigger, "/hydrodamp/sim/reset")
    assert cli.wait_for_service(timeout_sec=5.0)
    fut = cli.call_async(Trigger.Request())
    rclpy.spin_until_future_complete(ros_node, fut, timeout_sec=5.0)
    assert fut.result().success
    spin_until(ros_node, lambda: False, 1.0)  # drain what was queued before the reset
    assert truth.msgs[-1].position[1] == pytest.approx(math.radians(90), abs=math.radians(0.5))

    assert processes.stop(proc) == 0


def test_operator_passthrough_runs_the_open_loop_machine(processes, ros_node):
    plant = processes.node("hydrodamp_plant.plant_node", "plant", {"operator_passthrough": True})
    truth = subscribe(ros_node, JointState, "/hydrodamp/sim/joint_states")
    assert spin_until(ros_node, lambda: truth.msgs, 30.0), processes.log(plant)
    joy = ros_node.create_publisher(Joy, "/hydrodamp/operator/joy", 10)
    psi0 = truth.msgs[-1].position[1]
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        joy.publish(Joy(axes=[0.0, -1.0]))
        rclpy.spin_once(ros_node, timeout_sec=0.01)
    assert truth.msgs[-1].position[1] < psi0 - math.radians(5)
    assert processes.stop(plant) == 0


def test_bad_machine_file_is_refused_at_start(processes, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("extends: " + str((__import__("conftest").CONFIG / "crane.yaml")) + "\nsupply: {flow_lpm: -3}\n")
    proc = processes.node("hydrodamp_plant.plant_node", "plant_bad", {"machine": str(bad)})
    assert proc.wait(60) == 2
    log = processes.log(proc)
    assert "supply.flow_lpm" in log and "below the allowed range" in log


def test_sim_clock_mode_publishes_clock(processes, ros_node):
    from rosgraph_msgs.msg import Clock
    plant = processes.node("hydrodamp_plant.plant_node", "plant_sim", {"clock": "sim", "time_scale": 2.0})
    clocks = subscribe(ros_node, Clock, "/clock")
    raise_ = subscribe(ros_node, FluidPressure, "/hydrodamp/outer_boom/pressure/raise")
    assert spin_until(ros_node, lambda: len(clocks.msgs) > 10 and raise_.msgs, 30.0), processes.log(plant)
    t_wall0 = time.monotonic()
    c0 = clocks.msgs[-1].clock
    spin_until(ros_node, lambda: time.monotonic() - t_wall0 > 2.0, 3.0)
    c1 = clocks.msgs[-1].clock
    sim_dt = (c1.sec - c0.sec) + 1e-9 * (c1.nanosec - c0.nanosec)
    assert 2.0 * 0.7 < sim_dt / (time.monotonic() - t_wall0) < 2.0 * 1.1   # time_scale 2
    # stamps are simulated time, starting near zero, not the wall clock
    assert raise_.msgs[-1].header.stamp.sec < 1000
    # a reset restarts the simulator, not the graph's clock: time never runs backwards on /clock
    # (the other nodes' staleness checks and a live tuner's lever go by it)
    cli = ros_node.create_client(Trigger, "/hydrodamp/sim/reset")
    assert cli.wait_for_service(timeout_sec=5.0)
    n = len(clocks.msgs)
    fut = cli.call_async(Trigger.Request())
    rclpy.spin_until_future_complete(ros_node, fut, timeout_sec=5.0)
    assert fut.result().success
    spin_until(ros_node, lambda: len(clocks.msgs) > n + 50, 5.0)
    t = [c.clock.sec + 1e-9 * c.clock.nanosec for c in clocks.msgs]
    assert all(b > a for a, b in itertools.pairwise(t)), "the clock ran backwards"
    assert t[-1] > sim_dt
    assert processes.stop(plant) == 0


def test_lockstep_advances_a_sample_only_once_the_command_for_it_arrived(processes, ros_node):
    """clock=sim, lockstep: the plant publishes a sample and waits - however long - for the next
    command; each command lets it step exactly one sample (2 ms of simulated time); with no command
    it steps on only after lockstep_timeout_s (counted on /diagnostics)."""
    from rosgraph_msgs.msg import Clock
    plant = processes.node("hydrodamp_plant.plant_node", "plant_lockstep",
                           {"clock": "sim", "lockstep": True, "lockstep_timeout_s": 1.0})
    clocks = subscribe(ros_node, Clock, "/clock")
    diag = subscribe(ros_node, DiagnosticArray, "/diagnostics")
    cmd = ros_node.create_publisher(Float64MultiArray, "/hydrodamp/valve/command", 10)

    def sim_s():
        c = clocks.msgs[-1].clock
        return c.sec + 1e-9 * c.nanosec
    # before any command: one sample per lockstep timeout, no more
    assert spin_until(ros_node, lambda: len(clocks.msgs) >= 2, 30.0), processes.log(plant)
    assert spin_until(ros_node, lambda: cmd.get_subscription_count() > 0, 10.0)
    t0 = time.monotonic()
    spin_until(ros_node, lambda: False, 2.5)
    stepped = len(clocks.msgs)
    assert stepped <= 2 + math.ceil((time.monotonic() - t0) / 1.0) + 1      # not the 500 a free-running plant takes
    # each command: one more sample
    for i in range(20):
        n, t_before = len(clocks.msgs), sim_s()
        cmd.publish(Float64MultiArray(data=[0.0, 0.0]))
        assert spin_until(ros_node, lambda: len(clocks.msgs) > n, 2.0)
        assert sim_s() - t_before == pytest.approx(0.002, abs=1e-6)
        spin_until(ros_node, lambda: False, 0.05)          # and none while no command comes
        assert len(clocks.msgs) == n + 1
    status = [kv for d in diag.msgs for st in d.status for kv in st.values if kv.key == "lockstep_timeouts"]
    assert status and int(status[-1].value) >= 1
    assert processes.stop(plant) == 0


def test_lockstep_needs_the_sim_clock(processes):
    plant = processes.node("hydrodamp_plant.plant_node", "plant_lockstep_wall", {"lockstep": True})
    plant.wait(30)
    assert plant.returncode == 2
    assert "lockstep: True: needs clock:=sim" in processes.log(plant)


def test_parameters_load_from_a_yaml_file(processes, ros_node, tmp_path):
    """Parameters come from --params-file like on a full ROS install: initial angles and load applied."""
    import yaml

    from conftest import CONFIG
    params = yaml.safe_load((CONFIG / "plant_node.yaml").read_text())
    params["hydrodamp_plant"]["ros__parameters"].update(initial_deg=[40.0, 120.0], load_kg=500.0)
    f = tmp_path / "plant_params.yaml"
    f.write_text(yaml.safe_dump(params))
    import sys
    plant = processes.start([sys.executable, "-m", "hydrodamp_plant.plant_node", "--ros-args", "--params-file", str(f)],
                            "plant_params")
    truth = subscribe(ros_node, JointState, "/hydrodamp/sim/joint_states")
    assert spin_until(ros_node, lambda: truth.msgs, 30.0), processes.log(plant)
    assert truth.msgs[-1].position[0] == pytest.approx(math.radians(40), abs=math.radians(0.5))
    assert truth.msgs[-1].position[1] == pytest.approx(math.radians(120), abs=math.radians(0.5))
    assert processes.stop(plant) == 0


def _fifo_permitted() -> bool:
    import subprocess
    import sys
    probe = "import os; os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))"
    return subprocess.run([sys.executable, "-c", probe], capture_output=True).returncode == 0


def _policies(pid: int) -> list[int]:
    """The scheduling policy of every thread of a process (/proc/<pid>/task/*/stat field 41)."""
    import os
    out = []
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/stat") as f:
                out.append(int(f.read().rsplit(")", 1)[1].split()[38]))
        except FileNotFoundError:
            pass
    return out


@pytest.mark.skipif(not _fifo_permitted(), reason="SCHED_FIFO is not permitted here")
def test_realtime_priority_puts_every_thread_on_sched_fifo_and_is_not_changed_live(processes, ros_node):
    import os

    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    plant = processes.node("hydrodamp_plant.plant_node", "plant_rt", {"realtime_priority": 10})
    truth = subscribe(ros_node, JointState, "/hydrodamp/sim/joint_states")
    assert spin_until(ros_node, lambda: truth.msgs, 30.0), processes.log(plant)
    pol = _policies(plant.pid)
    assert len(pol) > 5 and all(p == os.SCHED_FIFO for p in pol), pol
    assert "SCHED_FIFO 10 for" in processes.log(plant)
    cli = ros_node.create_client(SetParameters, "/hydrodamp_plant/set_parameters")
    assert cli.wait_for_service(timeout_sec=10.0)
    fut = cli.call_async(SetParameters.Request(parameters=[Parameter("realtime_priority", value=20).to_parameter_msg()]))
    assert spin_until(ros_node, fut.done, 10.0)
    res = fut.result().results[0]
    assert not res.successful and "start-up only" in res.reason
    assert processes.stop(plant) == 0
    # the default leaves the normal scheduler alone
    plain = processes.node("hydrodamp_plant.plant_node", "plant_plain")
    time.sleep(0.5)
    spin_until(ros_node, lambda: False, 0.5)        # whatever the first plant still had in flight
    truth.msgs.clear()
    assert spin_until(ros_node, lambda: len(truth.msgs) > 50, 30.0), processes.log(plain)
    assert all(p == os.SCHED_OTHER for p in _policies(plain.pid))
    assert processes.stop(plain) == 0
