"""`ros2 launch hydrodamp_bringup excavator.launch.py` on a full ROS install: the nodes of
config/suite_excavator.yaml, as `hydrodamp launch --suite suite_excavator` starts them without ROS's launch."""
from hydrodamp_bringup.ros_launch import suite_launch_description


def generate_launch_description():
    return suite_launch_description("suite_excavator")
