"""`ros2 launch hydrodamp_bringup crane.launch.py` on a full ROS install: the crane suite of
config/suite_crane.yaml (plant, estimator, controller, recorder), DDS on loopback by default.

Arguments: mode:=damping|open_loop, record:=true|false, realtime_priority:=50 (SCHED_FIFO of the plant
and the controller; 0 = the normal scheduler). Without ROS (PyPI), `hydrodamp launch` does the same.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, SetEnvironmentVariable
from launch.conditions import IfCondition
from launch.substitutions import EnvironmentVariable, LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    mode = LaunchConfiguration("mode")
    record = LaunchConfiguration("record")
    rt = LaunchConfiguration("realtime_priority")
    return LaunchDescription([
        DeclareLaunchArgument("mode", default_value="damping"),
        DeclareLaunchArgument("record", default_value="true"),
        DeclareLaunchArgument("realtime_priority", default_value="50"),
        # the workplace's loopback rule unless the shell says otherwise
        SetEnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE",
                               EnvironmentVariable("ROS_AUTOMATIC_DISCOVERY_RANGE", default_value="LOCALHOST")),
        Node(package="hydrodamp_plant", executable="plant_node", name="hydrodamp_plant",
             parameters=[{"machine": "crane", "realtime_priority": rt}], output="screen"),
        Node(package="hydrodamp_estimator", executable="estimator_node", name="hydrodamp_estimator",
             parameters=[{"machine": "crane"}], output="screen"),
        Node(package="hydrodamp_controller", executable="controller_node", name="hydrodamp_controller",
             parameters=[{"machine": "crane", "schedule": "gain_schedule_crane", "mode": mode,
                          "realtime_priority": rt}], output="screen"),
        Node(package="hydrodamp_bags", executable="recorder", name="hydrodamp_recorder",
             condition=IfCondition(record), output="screen"),
    ])
