"""Episode inputs from a recorded bag (the tuner's `profile_from_bag`), on bags the bringup's writer makes.

Here rather than in the tuner's tests: the bringup depends on the tuner, so a tuner test importing the
bringup would make the packages' dependency graph cyclic for colcon."""
import math

import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Float64

from hydrodamp_bags.writer import BagWriter
from hydrodamp_common.errors import ConfigError
from hydrodamp_tuner.episode import profile_from_bag


def test_operator_commands_of_a_bag_become_the_episode_input(tmp_path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/hydrodamp/operator/joy", "sensor_msgs/msg/Joy")
    w.add_topic("/hydrodamp/sim/joint_states", "sensor_msgs/msg/JointState")
    w.add_topic("/hydrodamp/estimator/load_mass", "std_msgs/msg/Float64")
    t0 = 1_700_000_000_000_000_000
    js = JointState(name=["theta", "psi"], position=[math.radians(40), math.radians(95)], velocity=[0.0, 0.0],
                    effort=[0.0, 0.0])
    w.write("/hydrodamp/sim/joint_states", t0, serialize_message(js))
    for i in range(300):                                   # 3 s at 100 Hz: rest, raise at 0.7, rest
        lever = 0.7 if 100 <= i < 200 else 0.0
        w.write("/hydrodamp/operator/joy", t0 + i * 10_000_000, serialize_message(Joy(axes=[0.0, lever])))
    w.write("/hydrodamp/estimator/load_mass", t0 + 2_990_000_000, serialize_message(Float64(data=480.0)))
    w.close()
    prof = profile_from_bag(bag, ["main_boom", "outer_boom"], ["theta", "psi"])
    names = ["main_boom", "outer_boom"]
    assert prof.command(0.5, names).tolist() == [0.0, 0.0]
    assert prof.command(1.5, names) == pytest.approx([0.0, 0.7], abs=1e-7)      # Joy axes are float32
    assert prof.command(2.5, names).tolist() == [0.0, 0.0]
    assert len(prof.commands["outer_boom"]) == 3           # the changes only, not 300 breakpoints
    assert prof.commands["outer_boom"][1, 0] == pytest.approx(1.0)
    assert prof.duration == pytest.approx(2.99 + 0.5)
    assert prof.initial_angles["outer_boom"] == pytest.approx(math.radians(95))
    assert prof.load == 480.0


def test_a_bag_without_operator_commands_is_refused(tmp_path):
    bag = tmp_path / "bag"
    w = BagWriter(bag)
    w.add_topic("/hydrodamp/estimator/load_mass", "std_msgs/msg/Float64")
    w.write("/hydrodamp/estimator/load_mass", 1, serialize_message(Float64(data=1.0)))
    w.close()
    with pytest.raises(ConfigError, match="has no /hydrodamp/operator/joy messages"):
        profile_from_bag(bag, ["main_boom", "outer_boom"], ["theta", "psi"])
