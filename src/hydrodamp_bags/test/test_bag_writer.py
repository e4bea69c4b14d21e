"""BagWriter without DDS: messages serialized with the Jazzy typestore go in, the same values come out."""
import time
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from hydrodamp_bags.recovery import recover
from hydrodamp_bags.writer import BagWriter

TS = get_typestore(Stores.ROS2_JAZZY)
FP = TS.types["sensor_msgs/msg/FluidPressure"]
HDR = TS.types["std_msgs/msg/Header"]
TIME = TS.types["builtin_interfaces/msg/Time"]


def fp(i):
    return TS.serialize_cdr(FP(header=HDR(stamp=TIME(sec=i // 500, nanosec=(i % 500) * 2_000_000), frame_id=""),
                               fluid_pressure=1e5 + i, variance=0.0), "sensor_msgs/msg/FluidPressure")


def read(path):
    with AnyReader([Path(path)]) as r:
        return [(c.topic, t, r.deserialize(raw, c.msgtype)) for c, t, raw in r.messages()]


def test_written_messages_read_back_with_topics_types_and_values(tmp_path):
    w = BagWriter(tmp_path / "bag")
    w.add_topic("/hydrodamp/outer_boom/pressure/raise", "sensor_msgs/msg/FluidPressure")
    for i in range(2000):
        assert w.write("/hydrodamp/outer_boom/pressure/raise", 1_000_000_000 + i * 2_000_000, bytes(fp(i)))
    stats = w.close()
    assert stats.written == 2000 and stats.dropped == 0
    assert (tmp_path / "bag" / "metadata.yaml").exists() and (tmp_path / "bag" / "bag.mcap").exists()
    got = read(tmp_path / "bag")
    assert len(got) == 2000 and got[0][0] == "/hydrodamp/outer_boom/pressure/raise"
    assert [m.fluid_pressure for _, _, m in got] == [1e5 + i for i in range(2000)]
    assert got[-1][1] == 1_000_000_000 + 1999 * 2_000_000


def test_the_bag_splits_by_duration(tmp_path):
    w = BagWriter(tmp_path / "run", flush_period_s=0.1, split_seconds=0.3)
    w.add_topic("/a", "sensor_msgs/msg/FluidPressure")
    for i in range(40):
        w.write("/a", i * 1_000_000, bytes(fp(i)))
        time.sleep(0.02)
    stats = w.close()
    assert len(stats.bags) >= 2
    total = sum(len(read(b)) for b in stats.bags)
    assert total == 40


def test_a_full_queue_drops_and_counts_instead_of_blocking(tmp_path):
    w = BagWriter(tmp_path / "q", queue_size=5)
    w.add_topic("/a", "sensor_msgs/msg/FluidPressure")
    t0 = time.perf_counter()
    ok = sum(w.write("/a", i, bytes(fp(i))) for i in range(20000))
    assert time.perf_counter() - t0 < 2.0                   # never blocks the caller
    stats = w.close()
    assert stats.dropped == 20000 - ok and stats.dropped > 0
    assert stats.written + stats.dropped == 20000


def test_an_existing_bag_directory_is_refused(tmp_path):
    (tmp_path / "x").mkdir()
    with pytest.raises(FileExistsError, match="the bag directory exists already"):
        BagWriter(tmp_path / "x")


def test_recovery_of_a_bag_without_metadata(tmp_path):
    w = BagWriter(tmp_path / "cut", flush_period_s=0.05)
    w.add_topic("/a", "sensor_msgs/msg/FluidPressure")
    for i in range(500):
        w.write("/a", i * 1_000_000, bytes(fp(i)))
    time.sleep(0.5)                                          # flushed
    # what a SIGKILL leaves: the .mcap as flushed so far, no metadata.yaml, no summary
    mcap = tmp_path / "cut" / "cut.mcap"
    cut = tmp_path / "killed"
    cut.mkdir()
    (cut / "killed.mcap").write_bytes(mcap.read_bytes() + b"\x06\x10\x00")   # plus a torn record
    w.close()
    out, n = recover(cut)
    assert n == 500
    assert [m.fluid_pressure for _, _, m in read(out)] == [1e5 + i for i in range(500)]


def test_a_negative_log_time_is_refused_and_the_recording_goes_on(tmp_path):
    w = BagWriter(tmp_path / "neg")
    w.add_topic("/a", "sensor_msgs/msg/FluidPressure")
    assert w.write("/a", 0, bytes(fp(0)))
    with pytest.raises(ValueError, match="must not be negative"):
        w.write("/a", -5, bytes(fp(1)))
    assert w.write("/a", 10, bytes(fp(2)))
    assert w.close().written == 2 and [t for _, t, _ in read(tmp_path / "neg")] == [0, 10]
