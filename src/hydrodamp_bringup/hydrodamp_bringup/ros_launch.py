"""Launch descriptions for ``ros2 launch`` on a full ROS install, made from the suite files.

A suite file (``config/suite_*.yaml``) is the one list of what a suite runs; ``hydrodamp launch``
starts it without ROS's launch system, and the launch files in ``launch/`` turn the same file into
``launch_ros`` Nodes here, so the two cannot drift apart. DDS stays on loopback unless the shell
says otherwise. Imported only by the launch files (launch_ros is not on PyPI).
"""
from __future__ import annotations

from .suite import executable_of, load_suite


def suite_launch_description(suite: str, overrides: dict[str, dict] | None = None):
    """The LaunchDescription of a suite file (a name in config/ or a path); ``overrides``: node
    name -> parameters replaced or added."""
    from launch import LaunchDescription
    from launch.actions import SetEnvironmentVariable
    from launch.substitutions import EnvironmentVariable
    from launch_ros.actions import Node
    actions = [SetEnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE",
                                      EnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE", default_value="LOCALHOST"))]
    for spec in load_suite(suite):
        if not spec.enabled:
            continue
        package, executable = executable_of(spec.module)
        params = dict(spec.params)
        params.update((overrides or {}).get(spec.name, {}))
        actions.append(Node(package=package, executable=executable, name=f"hydrodamp_{spec.name}",
                            parameters=[params], output="screen"))
    return LaunchDescription(actions)
