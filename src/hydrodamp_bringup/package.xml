<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hydrodamp_bringup</name>
  <version>0.1.0</version>
  <description>Suite-level tools: MCAP recorder and bag recovery.</description>
  <maintainer email="hydrodamp@example.com">hydrodamp developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hydrodamp_bags</exec_depend>
  <exec_depend>hydrodamp_can_bridge</exec_depend>
  <exec_depend>hydrodamp_common</exec_depend>
  <exec_depend>hydrodamp_controller</exec_depend>
  <exec_depend>hydrodamp_estimator</exec_depend>
  <exec_depend>hydrodamp_plant</exec_depend>
  <exec_depend>hydrodamp_tuner</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-can</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>sensor_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
