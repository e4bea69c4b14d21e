"""The recorder node with the plant in separate processes: round trip, clean stop, SIGKILL + recovery."""
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import FluidPressure

TOPIC = "/hydrodamp/outer_boom/pressure/raise"



def stamp(m):
    return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec


def recording(diag):
    """Messages the recorder says it has written so far (its /diagnostics), 0 before it reports."""
    vals = [{kv.key: kv.value for kv in st.values} for d in diag for st in d.status if st.name == "hydrodamp_recorder"]
    return int(vals[-1]["written"]) if vals else 0


def recorded(bag: Path, with_log_times: bool = False):
    with AnyReader([bag]) as r:
        conns = {c.topic: c for c in r.connections}
        rows = [(t, r.deserialize(raw, c.msgtype)) for c, t, raw in r.messages(connections=[conns[TOPIC]])]
    msgs = [m for _, m in rows]
    return (set(conns), msgs, [t for t, _ in rows]) if with_log_times else (set(conns), msgs)


def test_recorded_messages_equal_the_published_ones(processes, ros_node, tmp_path):
    plant = processes.node("hydrodamp_plant.plant_node", "plant")
    got = Inbox()
    ros_node.create_subscription(FluidPressure, TOPIC, got, 1000)
    assert spin_until(ros_node, lambda: len(got) > 50, 40.0), processes.log(plant)
    bag = tmp_path / "bag"
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    # a third of the suite's topics: with all nine at 500 Hz, the plant, the recorder and this test's
    # subscriber saturate the two cores and the test would measure the machine, not the recorder
    # (bench/record_throughput.py measures the whole suite)
    rec = processes.node("hydrodamp_bringup.recorder_node", "recorder",
                         {"output": str(bag), "topics": "^/hydrodamp/outer_boom/.*|^/hydrodamp/sim/joint_states$|^/diagnostics$"})
    assert spin_until(ros_node, lambda: recording(diag) > 1000, 30.0), processes.log(rec)
    spin_until(ros_node, lambda: False, 2.0)
    assert processes.stop(rec) == 0, processes.log(rec)
    topics, msgs, log_ns = recorded(bag, with_log_times=True)
    # the log time is each message's receive time, not the 5 ms poll's wake: the 500 Hz samples keep
    # their ~2 ms spacing (taken per wake, most would share a wake's time, spacing ~0)
    spacing = np.diff(np.array(log_ns, dtype=np.int64)) * 1e-9
    assert 1.5e-3 < float(np.median(spacing)) < 2.5e-3, float(np.median(spacing))
    for t in (TOPIC, "/hydrodamp/outer_boom/pressure/lower", "/hydrodamp/sim/joint_states", "/diagnostics"):
        assert t in topics, (t, topics)
    assert "/hydrodamp/main_boom/pressure/raise" not in topics          # the topic filter holds
    assert len(msgs) > 500
    by_stamp = {stamp(m): m.fluid_pressure for m in got}
    common = [m for m in msgs if stamp(m) in by_stamp]
    assert len(common) > 0.9 * len(msgs)
    assert all(m.fluid_pressure == by_stamp[stamp(m)] for m in common)   # decoded values, not CDR bytes
    # none lost: every sample this test received while the recorder ran is in the bag
    lo, hi = min(stamp(m) for m in msgs), max(stamp(m) for m in msgs)
    in_bag = {stamp(m) for m in msgs}
    missing = [s for s in by_stamp if lo <= s <= hi and s not in in_bag]
    assert not missing, f"{len(missing)} of {len(in_bag)} samples missing from the bag"
    # the mcap reader with the ROS 2 decoder opens it too
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with (bag / "bag.mcap").open("rb") as f:
        n = sum(1 for _s, _c, _m, dec in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=[TOPIC]))
    assert n == len(msgs)
    processes.stop(plant)


def test_a_killed_recorder_leaves_a_recoverable_bag(processes, ros_node, tmp_path):
    plant = processes.node("hydrodamp_plant.plant_node", "plant")
    got = Inbox()
    ros_node.create_subscription(FluidPressure, TOPIC, got, 1000)
    assert spin_until(ros_node, lambda: len(got) > 50, 40.0), processes.log(plant)
    bag = tmp_path / "killed"
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    rec = processes.node("hydrodamp_bringup.recorder_node", "recorder", {"output": str(bag), "flush_period_s": 0.5})
    assert spin_until(ros_node, lambda: recording(diag) > 1000, 30.0), processes.log(rec)
    spin_until(ros_node, lambda: False, 3.0)                             # 3 s more of 500 Hz on TOPIC
    os.killpg(rec.pid, signal.SIGKILL)
    rec.wait()
    assert not (bag / "metadata.yaml").exists()                          # what SIGKILL leaves
    r = subprocess.run([sys.executable, "-m", "hydrodamp_bringup.bag_recovery", str(bag)],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stderr
    _, msgs = recorded(tmp_path / "killed_recovered")
    # at least the 3 s of 500 Hz before the kill, less one flush period (0.5 s) at most
    assert len(msgs) > 2.5 * 500, len(msgs)
    assert all(m.fluid_pressure == m.fluid_pressure for m in msgs)
    processes.stop(plant)
