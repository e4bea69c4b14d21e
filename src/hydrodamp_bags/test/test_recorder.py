"""The recorder node with the plant in separate processes: round trip, clean stop, SIGKILL + recovery."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import REPO, Inbox, spin_until

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import QoSProfile, ReliabilityPolicy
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


def running_plant(processes, ros_node, params: dict):
    """A plant node publishing (its raise workport seen here), and this test's inbox of /diagnostics:
    (the plant's process, the raise messages, the diagnostics)."""
    plant = processes.node("hydrodamp_plant.plant_node", "plant", params)
    got, diag = Inbox(), Inbox()
    ros_node.create_subscription(FluidPressure, TOPIC, got, 1000)
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    assert spin_until(ros_node, lambda: len(got) > 50, 40.0), processes.log(plant)
    return plant, got, diag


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
    plant, got, diag = running_plant(processes, ros_node, {"clock": "sim", "time_scale": 0.5})
    bag = tmp_path / "bag"
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder", {"output": str(bag)})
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
    for topic, ts in check_mcap_independently(bag / "bag.mcap").items():     # CRCs; log time per topic
        assert all(b >= a for a, b in zip(ts, ts[1:])), topic


def test_a_killed_recorder_leaves_a_recoverable_bag(processes, ros_node, tmp_path):
    plant, got, diag = running_plant(processes, ros_node, {})
    bag = tmp_path / "killed"
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder", {"output": str(bag), "flush_period_s": 0.5})
    assert spin_until(ros_node, lambda: recording(diag) > 1000, 30.0), processes.log(rec)
    spin_until(ros_node, lambda: False, 3.0)                             # 3 s more of 500 Hz on TOPIC
    os.killpg(rec.pid, signal.SIGKILL)
    rec.wait()
    assert not (bag / "metadata.yaml").exists()                          # what SIGKILL leaves
    r = subprocess.run([sys.executable, "-m", "hydrodamp_bags.recovery", str(bag)],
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
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder", {"output": str(bag)})
    assert spin_until(ros_node, lambda: recording(diag) > 1000, 60.0), processes.log(rec) + processes.log(plant)
    end = time.monotonic() + 30.0
    while rec.poll() is None and time.monotonic() < end:      # SIGINT every 10 ms until it has ended
        os.kill(rec.pid, signal.SIGINT)
        time.sleep(0.01)
    assert rec.wait(5) == 0, processes.log(rec)
    _, msgs = recorded(bag)          # closed: read with its metadata, the 500 Hz pressure in it
    assert len(msgs) > 100
    processes.stop(plant)


def test_what_dds_lost_before_the_recorder_took_it_is_counted_and_said(processes, ros_node, tmp_path):
    """A subscription of 10 messages and a burst of 3000: DDS drops most of the burst at the
    recorder's reader, and its writer never sees them. The recorder counts them from the publisher's
    sequence numbers: what the bag holds plus what it says it lost is every message published from
    the first it got to the last, exactly - on /diagnostics as a WARN, and again when it stops."""
    topic = "/hydrodamp/test/burst"
    pub = ros_node.create_publisher(FluidPressure, topic, QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE))
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    bag = tmp_path / "burst"
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder", {"output": str(bag), "reader_depth": 10})
    sent = 0

    def send(n: int, pause_s: float) -> None:
        nonlocal sent
        for _ in range(n):
            pub.publish(FluidPressure(fluid_pressure=float(sent)))
            sent += 1
            if pause_s:
                spin_until(ros_node, lambda: False, pause_s)
    assert spin_until(ros_node, lambda: pub.get_subscription_count() > 0, 30.0), processes.log(rec)
    send(20, 0.02)                                   # the pair is up and carrying
    send(3000, 0.0)
    send(20, 0.02)                                   # a loss at the burst's end shows as a jump here
    assert spin_until(ros_node, lambda: any(kv.key == "lost" and int(kv.value) > 0 for d in diag[-3:]
                                            for st in d.status for kv in st.values), 5.0), processes.log(rec)
    warn = [st for d in diag for st in d.status if st.name == "hydrodamp_recorder"][-1]
    assert warn.level == DiagnosticStatus.WARN and "lost in DDS" in warn.message, warn
    assert processes.stop(rec) == 0, processes.log(rec)
    said = re.search(r"recorder: (\d+) messages lost before the recorder took them \(([^)]*)\)", processes.log(rec))
    assert said, processes.log(rec)
    lost = int(said.group(1))
    assert said.group(2) == f"{topic}: {lost}"
    with AnyReader([bag]) as r:
        c = next(c for c in r.connections if c.topic == topic)
        got = [round(r.deserialize(raw, c.msgtype).fluid_pressure) for _, _, raw in r.messages([c])]
    assert got == sorted(set(got)) and got[-1] == sent - 1, (got[:5], got[-5:], sent)
    assert lost > 1000, lost                                              # the case happened
    assert len(got) + lost == got[-1] - got[0] + 1, (len(got), lost, got[0], got[-1])


def check_mcap_independently(mcap_path: Path) -> dict[str, list[int]]:
    """The bag's MCAP file read record by record with the mcap package (not rosbags): every chunk
    carries the CRC32 of its records and it matches, none is empty or has a placeholder time range;
    the log times per topic, in the order they were written."""
    from binascii import crc32

    from mcap.reader import make_reader
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader
    with mcap_path.open("rb") as f:
        chunks = [r for r in StreamReader(f, emit_chunks=True).records if isinstance(r, Chunk)]
    assert chunks
    for c in chunks:
        assert c.compression == "" and c.uncompressed_crc != 0 and crc32(c.data) == c.uncompressed_crc
        assert c.message_start_time <= c.message_end_time < 2**63 - 1
    times: dict[str, list[int]] = {}
    with mcap_path.open("rb") as f:
        for _schema, channel, message in make_reader(f, validate_crcs=True).iter_messages(log_time_order=False):
            times.setdefault(channel.topic, []).append(message.log_time)
    return times


def test_on_the_simulated_clock_log_times_are_one_clock_monotonic_and_near_the_stamps(processes, ros_node, tmp_path):
    """The recorder on /clock logs each message at its receive time on the simulated clock: per
    topic never going back, and within a few ms of the sample's own stamp (the wall-clock delay
    subtracted from the simulated clock made them go back hundreds of times per topic)."""
    plant, got, diag = running_plant(processes, ros_node, {"clock": "sim", "time_scale": 0.5})
    bag = tmp_path / "sim"
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder_sim", {"output": str(bag), "use_sim_time": True})
    assert spin_until(ros_node, lambda: recording(diag) > 5000, 40.0), processes.log(rec)
    assert processes.stop(rec) == 0, processes.log(rec)
    times = check_mcap_independently(bag / "sim.mcap")
    for topic, ts in times.items():
        assert all(b >= a for a, b in zip(ts, ts[1:])), topic
    _, msgs, logged = recorded(bag, with_log_times=True)
    import numpy as np
    lag = np.array(logged[100:], float) - np.array([stamp(m) for m in msgs[100:]], float)
    assert np.percentile(np.abs(lag), 99) < 20e6, np.percentile(lag, [1, 50, 99])    # ns: within 20 ms
    processes.stop(plant)


def test_a_failing_writer_is_an_error_at_once_and_ends_the_recorder(processes, ros_node, tmp_path):
    """The disk refuses the bag's writes (a file size limit: EFBIG on the MCAP file): the recorder
    says ERROR on /diagnostics within a second and ends with one line and exit 1, instead of
    staying 'OK' until Ctrl-C."""
    import resource
    plant = processes.node("hydrodamp_plant.plant_node", "plant")
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 200)
    bag = tmp_path / "full"
    # 4 MiB: several seconds of the plant's topics, so the recorder's diagnostics reach this test
    # before it fails; the limit binds DDS's shared-memory segments too (256 KiB was too small for
    # them: the transport fell back to UDP and the ERROR left before discovery matched this test)
    limit = 4 * 1024 * 1024

    def small_disk():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)         # a write past the limit fails with EFBIG
    log = (tmp_path / "rec.log").open("wb")
    rec = subprocess.Popen([sys.executable, "-m", "hydrodamp_bags.recorder_node", "--ros-args", "-p",
                            f"output:={bag}", "-p", "flush_period_s:=0.2"], stdout=log, stderr=subprocess.STDOUT,
                           preexec_fn=small_disk, start_new_session=True, cwd=REPO)
    try:
        ended = time.monotonic() + 60
        while rec.poll() is None and time.monotonic() < ended:
            rclpy.spin_once(ros_node, timeout_sec=0.05)
        text = (tmp_path / "rec.log").read_text()
        assert rec.returncode == 1, text
        errors = [st for d in diag for st in d.status if st.name == "hydrodamp_recorder" and st.level == b"\x02"]
        assert errors and "bag writer failed" in errors[-1].message, text
        assert "File too large" in text and "Traceback" not in text, text
    finally:
        from conftest import stop_tree
        stop_tree(rec)
        processes.stop(plant)


def test_a_topic_of_a_type_outside_the_allowed_packages_is_named_and_not_recorded(processes, ros_node, tmp_path):
    """A peer publishing a type of a package the recorder does not allow (lifecycle_msgs here, which a
    DDS peer could name as anything): the recorder records the topics beside it, not that one, and
    names it on /diagnostics."""
    from lifecycle_msgs.msg import State
    from std_msgs.msg import Float64MultiArray
    odd = ros_node.create_publisher(State, "/hydrodamp/odd_type", 10)
    even = ros_node.create_publisher(Float64MultiArray, "/hydrodamp/even_type", 10)
    diag = Inbox()
    ros_node.create_subscription(DiagnosticArray, "/diagnostics", diag, 100)
    bag = tmp_path / "bag"
    rec = processes.node("hydrodamp_bags.recorder_node", "recorder", {"output": str(bag), "discovery_period_s": 0.1})

    def not_recorded() -> str:
        vals = [{kv.key: kv.value for kv in st.values} for d in diag for st in d.status if st.name == "hydrodamp_recorder"]
        return vals[-1].get("not_recorded", "") if vals else ""

    def publish_until(cond, timeout):
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end and not cond():
            odd.publish(State(id=3, label="active"))
            even.publish(Float64MultiArray(data=[1.0]))
            spin_until(ros_node, lambda: False, 0.05)
        return cond()
    assert publish_until(lambda: "/hydrodamp/odd_type (lifecycle_msgs/msg/State)" in not_recorded() and recording(diag) > 5,
                         30.0), (not_recorded(), processes.log(rec))
    assert processes.stop(rec) == 0, processes.log(rec)
    with AnyReader([bag]) as r:
        topics = {c.topic for c in r.connections}
    assert "/hydrodamp/even_type" in topics and "/hydrodamp/odd_type" not in topics, topics
