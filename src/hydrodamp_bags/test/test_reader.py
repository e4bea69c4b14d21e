"""The one reader: a bag by its directory or its .mcap, its time base and topics with counts,
typed messages in a time window, and one error naming the file and the reason."""
import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hydrodamp_bags import reader
from hydrodamp_bags.writer import BagWriter
from hydrodamp_common.errors import ConfigError

TS = get_typestore(Stores.ROS2_JAZZY)
FP = TS.types["sensor_msgs/msg/FluidPressure"]
ARR = TS.types["std_msgs/msg/Float64MultiArray"]
LAY, HDR, TIME = TS.types["std_msgs/msg/MultiArrayLayout"], TS.types["std_msgs/msg/Header"], TS.types["builtin_interfaces/msg/Time"]
RAISE, CMD = "/hydrodamp/boom/pressure/raise", "/hydrodamp/valve/command"


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp("reader") / "bag"
    w = BagWriter(path)
    w.add_topic(RAISE, "sensor_msgs/msg/FluidPressure")
    w.add_topic(CMD, "std_msgs/msg/Float64MultiArray")
    for i in range(500):                                 # 1 s at 500 Hz from t = 10 s
        t = 10_000_000_000 + i * 2_000_000
        m = FP(header=HDR(stamp=TIME(sec=t // 10**9, nanosec=t % 10**9), frame_id=""), fluid_pressure=1e5 * i, variance=0.0)
        w.write(RAISE, t, bytes(TS.serialize_cdr(m, "sensor_msgs/msg/FluidPressure")))
        if i % 5 == 0:
            c = ARR(layout=LAY(dim=[], data_offset=0), data=np.array([0.01 * i]))
            w.write(CMD, t, bytes(TS.serialize_cdr(c, "std_msgs/msg/Float64MultiArray")))
    w.close()
    return path


def test_info_gives_the_time_base_and_every_topic_with_its_type_and_count(bag):
    for given in (bag, bag / "bag.mcap"):
        i = reader.info(given)
        assert (i.start_ns, i.end_ns) == (10_000_000_000, 10_000_000_000 + 499 * 2_000_000)
        assert i.topics == {RAISE: reader.TopicInfo("sensor_msgs/msg/FluidPressure", 500),
                            CMD: reader.TopicInfo("std_msgs/msg/Float64MultiArray", 100)}


def test_messages_come_typed_in_their_time_window(bag):
    got = list(reader.read_messages(bag, [RAISE], start_ns=10_200_000_000, stop_ns=10_400_000_000))
    assert len(got) == 100 and {t for t, _, _ in got} == {RAISE}
    assert got[0][1] == 10_200_000_000 and got[-1][1] == 10_398_000_000
    assert [reader.stamp_ns(m) for _, _, m in got] == [t for _, t, _ in got]
    assert got[0][2].fluid_pressure == 1e5 * 100


def test_a_bare_mcap_and_a_wrong_type_are_refused_naming_the_file(bag, tmp_path):
    lone = tmp_path / "lone.mcap"
    lone.write_bytes((bag / "bag.mcap").read_bytes())
    with pytest.raises(ConfigError, match=r"bag: '.*lone\.mcap': an \.mcap without its bag's metadata\.yaml"):
        reader.info(lone)
    assert reader.expected_type("/hydrodamp/crane_tip/imu") == "sensor_msgs/msg/Imu"     # from the topic table
    assert reader.expected_type("/hydrodamp/valve/feedback") == "std_msgs/msg/Float64MultiArray"
    assert reader.expected_type("/somebody/else") is None
