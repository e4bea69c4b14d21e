"""The recorder resolves a topic's type only within the allowed message packages, and never imports
another: a DDS peer may name any module as its type."""
import importlib

import pytest

pytest.importorskip("rclpy")
from sensor_msgs.msg import FluidPressure

from hydrodamp_bags import recorder_node


def test_an_allowed_type_is_its_message_class():
    assert recorder_node.message_class("sensor_msgs/msg/FluidPressure") is FluidPressure


@pytest.mark.parametrize("name", ["lifecycle_msgs/msg/State", "os/msg/System", "sensor_msgs/msg/../os",
                                  "sensor_msgs/srv/SetCameraInfo", "sensor_msgs.msg.FluidPressure", ""])
def test_any_other_name_is_refused_without_importing_anything(name, monkeypatch):
    imported = []
    monkeypatch.setattr(importlib, "import_module", lambda mod, *a: imported.append(mod))
    with pytest.raises(ValueError, match="not a message type of the allowed packages"):
        recorder_node.message_class(name)
    assert imported == []
