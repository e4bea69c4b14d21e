"""`ros2 launch hydrodamp_bringup crane_can.launch.py` on a full ROS install: the nodes of
config/suite_crane_can.yaml, as `hydrodamp launch --suite suite_crane_can` starts them without ROS's launch."""
from hydrodamp_bringup.ros_launch import suite_launch_description


def generate_launch_description():
    return suite_launch_description("suite_crane_can")
