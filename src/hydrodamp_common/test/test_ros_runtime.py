"""ros_runtime's helpers that need no running node."""
import pytest


def test_a_stamp_rounds_into_the_next_second_not_back_to_the_start_of_its_own():
    pytest.importorskip("rclpy")
    from hydrodamp_common.ros_runtime import seconds_of, stamp_of
    # 1000 periods of 2 ms summed in floating point land a hair below 2 s
    t = 0.0
    for _ in range(1000):
        t += 0.002
    s = stamp_of(t)
    assert (s.sec, s.nanosec) == (2, 0)
    assert seconds_of(stamp_of(1.25)) == 1.25 and stamp_of(3.0000000004).nanosec == 0


def test_a_whole_number_for_a_double_parameter_is_taken_as_the_number():
    from hydrodamp_common.ros_runtime import describe, widen_integer_overrides

    class Node:
        PARAMETERS = (("load_kg", -1.0, describe("load")), ("initial_deg", [float("nan")], describe("angles")),
                      ("seed", 0, describe("an integer")), ("machine", "crane", describe("a name")))
    argv = ["plant", "--ros-args", "-p", "load_kg:=120", "-p", "initial_deg:=[45, 100]", "-p", "seed:=3",
            "-p", "machine:=excavator", "-p", "plant:load_kg:=7"]
    assert widen_integer_overrides(Node, argv) == [
        "plant", "--ros-args", "-p", "load_kg:=120.0", "-p", "initial_deg:=[45.0,100.0]", "-p", "seed:=3",
        "-p", "machine:=excavator", "-p", "plant:load_kg:=7.0"]
    assert widen_integer_overrides(Node, ["plant"]) == ["plant"]
