"""The recorder node with the plant in separate processes: round trip, clean stop, SIGKILL + recovery."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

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


def message_stamp(topic: str, m) -> int:
    """A message's sample stamp in ns: the header's, the supply power's own stamp field."""
    if topic == "/hydrodamp/sim/supply_power":
        return round(m.data[0] * 1e9)
    return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec


def test_recorded_messages_equal_the_published_ones(processes, ros_node, tmp_path):
    """Every topic the plant publishes, none lost: on the simulated clock each sample's stamp is a
    multiple of the 2 ms period, a sequence number the bag can be checked against, from the first
    sample each topic's subscription got to the last one the plant says it sent (its final
    /diagnostics). Half the real-time pace: the plant, the recorder and this test's subscriber share
    two cores."""
    plant = processes.node("hydrodamp_plant.plant_node", "plant", {"clock": "sim", "time_scale": 0.5})
    got = Inbox()
    ros_node.create_subscription(FluidPressure, TOPIC, got, 1000)
    assert spin_until(ros_node, lambda: len(got) > 50, 40.0), processes.log(plant)
    bag = tmp_path / "bag"
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    rec = processes.node("hydrodamp_bringup.recorder_node", "recorder", {"output": str(bag)})
    assert spin_until(ros_node, lambda: recording(diag) > 5000, 40.0), processes.log(rec)
    spin_until(ros_node, lambda: False, 2.0)
    assert processes.stop(plant) == 0, processes.log(plant)       # first: its last word is in the bag
    spin_until(ros_node, lambda: False, 1.0)
    assert processes.stop(rec) == 0, processes.log(rec)
    with AnyReader([bag]) as r:
        conns = {c.topic: c for c in r.connections}
        stamps: dict[str, list[int]] = {}
        last = None
        for c, t, raw in r.messages(connections=list(conns.values())):
            m = r.deserialize(raw, c.msgtype)
            if c.topic == "/diagnostics":
                for st in m.status:
                    if st.name.startswith("hydrodamp_plant"):
                        last = int({kv.key: kv.value for kv in st.values}["last_sample_stamp_ns"])
            elif c.topic != "/clock":
                stamps.setdefault(c.topic, []).append(message_stamp(c.topic, m))
    plant_topics = {"/hydrodamp/main_boom/pressure/raise", "/hydrodamp/main_boom/pressure/lower", TOPIC,
                    "/hydrodamp/outer_boom/pressure/lower", "/hydrodamp/supply/pressure", "/hydrodamp/tank/pressure",
                    "/hydrodamp/outer_boom_tip/imu", "/hydrodamp/sim/joint_states", "/hydrodamp/sim/supply_power"}
    assert plant_topics <= set(stamps), set(stamps)
    assert last is not None, "the plant's final diagnostics are not in the bag"
    for topic in sorted(plant_topics):
        k = sorted(round(x / 2_000_000) for x in stamps[topic])
        expected = range(k[0], round(last / 2_000_000) + 1)
        assert len(k) == len(set(k)), f"{topic}: a sample recorded twice"
        missing = sorted(set(expected) - set(k))
        assert not missing and len(k) == len(expected), (topic, len(missing), len(k), len(expected))
    # decoded values, not CDR bytes: the test's own copy of the raise workport equals the bag's
    with AnyReader([bag]) as r:
        c = next(c for c in r.connections if c.topic == TOPIC)
        in_bag = {stamp(m): m.fluid_pressure for m in (r.deserialize(raw, c.msgtype) for _, _, raw in r.messages([c]))}
    common = [g for g in got if stamp(g) in in_bag]
    assert len(common) > 1000 and all(in_bag[stamp(g)] == g.fluid_pressure for g in common)
    # the mcap reader with the ROS 2 decoder opens it too
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with (bag / "bag.mcap").open("rb") as f:
        n = sum(1 for _s, _c, _m, dec in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=[TOPIC]))
    assert n == len(in_bag)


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


def test_ctrl_c_pressed_again_while_the_bag_closes_keeps_the_bag(processes, ros_node, tmp_path):
    """The first SIGINT stops the recorder; the ones after it (an impatient second Ctrl-C, a dead
    launcher's parent-death signal repeated per thread) must not kill it before the bag is closed."""
    plant = processes.node("hydrodamp_plant.plant_node", "plant")
    bag = tmp_path / "twice"
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    rec = processes.node("hydrodamp_bringup.recorder_node", "recorder", {"output": str(bag)})
    assert spin_until(ros_node, lambda: recording(diag) > 1000, 60.0), processes.log(rec) + processes.log(plant)
    end = time.monotonic() + 30.0
    while rec.poll() is None and time.monotonic() < end:      # SIGINT every 10 ms until it has ended
        os.kill(rec.pid, signal.SIGINT)
        time.sleep(0.01)
    assert rec.wait(5) == 0, processes.log(rec)
    _, msgs = recorded(bag)          # closed: read with its metadata, the 500 Hz pressure in it
    assert len(msgs) > 100
    processes.stop(plant)
