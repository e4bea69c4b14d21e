"""DDS settings every process that touches rclpy applies before ``rclpy.init`` (no rclpy import here,
so a command can apply them before it decides to import rclpy at all)."""
from __future__ import annotations

import os


def loopback_default() -> None:
    """DDS discovery on loopback unless the caller's environment says otherwise (workplace rule:
    Fast DDS would otherwise send multicast; an ECU PC that must reach other hosts sets the variable).
    The variable is read at ``rclpy.init``, not at import."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
