"""`ros2 launch hydrodamp_bringup wheel_loader.launch.py` on a full ROS install: the nodes of
config/suite_wheel_loader.yaml, as `hydrodamp launch --suite suite_wheel_loader` starts them without ROS's launch."""
from hydrodamp_bringup.ros_launch import suite_launch_description


def generate_launch_description():
    return suite_launch_description("suite_wheel_loader")
