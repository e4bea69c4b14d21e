"""The player in its own process: a recorded bag comes back on its topics, in order, with its timing."""
import pytest

from conftest import Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from rosbags.typesys import Stores, get_typestore
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, Joy

from hydrodamp_bags.writer import BagWriter

TS = get_typestore(Stores.ROS2_JAZZY)



def make_bag(path, n=1000):
    FP, JOY = TS.types["sensor_msgs/msg/FluidPressure"], TS.types["sensor_msgs/msg/Joy"]
    HDR, TIME = TS.types["std_msgs/msg/Header"], TS.types["builtin_interfaces/msg/Time"]
    w = BagWriter(path)
    w.add_topic("/hydrodamp/outer_boom/pressure/raise", "sensor_msgs/msg/FluidPressure")
    w.add_topic("/hydrodamp/operator/joy", "sensor_msgs/msg/Joy")
    import numpy as np
    for i in range(n):
        t = 5_000_000_000 + i * 2_000_000
        hdr = HDR(stamp=TIME(sec=t // 10**9, nanosec=t % 10**9), frame_id="")
        w.write("/hydrodamp/outer_boom/pressure/raise", t,
                bytes(TS.serialize_cdr(FP(header=hdr, fluid_pressure=1e5 + i, variance=0.0), FP.__msgtype__)))
        if i % 5 == 0:
            joy = JOY(header=hdr, axes=np.array([0.0, i / n], dtype=np.float32), buttons=np.array([], dtype=np.int32))
            w.write("/hydrodamp/operator/joy", t, bytes(TS.serialize_cdr(joy, JOY.__msgtype__)))
    w.close()


def test_the_player_replays_selected_topics_with_the_recorded_timing(processes, ros_node, tmp_path):
    bag = tmp_path / "ep"
    make_bag(bag)
    p, joy, clk = Inbox(), Inbox(), Inbox()
    ros_node.create_subscription(FluidPressure, "/hydrodamp/outer_boom/pressure/raise", p, 2000)
    ros_node.create_subscription(Joy, "/hydrodamp/operator/joy", joy, 2000)
    ros_node.create_subscription(Clock, "/clock", clk, 2000)
    proc = processes.node("hydrodamp_bags.player_node", "player",
                          {"bag": str(bag), "topics": "^/hydrodamp/operator/joy$", "clock": True, "start_delay_s": 2.0,
                           "min_subscribers": 1})
    assert spin_until(ros_node, lambda: proc.poll() is not None, 30.0), processes.log(proc)
    spin_until(ros_node, lambda: False, 0.5)
    assert proc.returncode == 0, processes.log(proc)
    assert not p                                            # not selected: not played
    assert len(joy) >= 190                                  # 200 recorded (a few may be lost at discovery)
    axes = [m.axes[1] for m in joy]
    assert axes == sorted(axes)                             # in order
    assert clk and clk[-1].clock.sec == 6                   # the bag's time on /clock (5 s + 2 s of samples)
    # timing: 200 Joy messages 10 ms apart in the bag -> ~2 s of playback
    rate = processes.node("hydrodamp_bags.player_node", "player_fast",
                          {"bag": str(bag), "rate": 4.0, "start_delay_s": 2.0, "min_subscribers": 1})
    n0 = len(p)
    assert spin_until(ros_node, lambda: rate.poll() is not None, 30.0)
    assert len(p) - n0 >= 950 and [m.fluid_pressure for m in p[n0:]] == sorted(m.fluid_pressure for m in p[n0:])


def test_a_bag_without_metadata_is_refused(tmp_path):
    import subprocess
    import sys
    (tmp_path / "broken").mkdir()
    r = subprocess.run([sys.executable, "-m", "hydrodamp_bags.player_node", "--ros-args", "-p", f"bag:={tmp_path / 'broken'}"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "bag_recover" in r.stderr


def test_the_player_refuses_to_drive_a_running_controller_unless_told(processes, ros_node, tmp_path):
    """A bag's levers into a graph where a damping controller runs would move the machine: the player
    refuses (exit 1, ERROR on /diagnostics, no message played) unless into_live_graph:=true, and then
    it plays and says so (WARN)."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.node import Node
    bag = tmp_path / "ep"
    make_bag(bag, n=1500)                              # 3 s: the WARN repeats every second while it plays
    controller = Node("hydrodamp_controller")          # what the player looks for in the graph
    try:
        joy, diag = Inbox(), Inbox()
        ros_node.create_subscription(Joy, "/hydrodamp/operator/joy", joy, 2000)
        ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
        params = {"bag": str(bag), "topics": "^/hydrodamp/operator/joy$", "start_delay_s": 2.0, "min_subscribers": 1}
        proc = processes.node("hydrodamp_bags.player_node", "player_refused", params)
        assert spin_until(ros_node, lambda: proc.poll() is not None, 30.0), processes.log(proc)
        spin_until(ros_node, lambda: False, 0.5)
        assert proc.returncode == 1, processes.log(proc)
        assert not joy
        st = [s for d in diag for s in d.status if s.name == "hydrodamp_player"]
        assert st and st[-1].level == DiagnosticStatus.ERROR and "into_live_graph" in st[-1].message
        told = processes.node("hydrodamp_bags.player_node", "player_told", {**params, "into_live_graph": True})
        assert spin_until(ros_node, lambda: told.poll() is not None, 30.0), processes.log(told)
        spin_until(ros_node, lambda: False, 0.5)
        assert told.returncode == 0 and len(joy) >= 50, processes.log(told)
        st = [s for d in diag for s in d.status if s.name == "hydrodamp_player"]
        assert st[-1].level == DiagnosticStatus.WARN and "live graph" in st[-1].message
    finally:
        controller.destroy_node()
