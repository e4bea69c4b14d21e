<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hydrodamp_bags</name>
  <version>0.1.0</version>
  <description>The suite's bags: one reader (directory or .mcap, topics, typed messages, errors naming the file), one writer (rosbag2 + MCAP with chunk CRCs and fsync), recovery of a killed recording, the MCAP recorder node and the player node.</description>
  <maintainer email="hydrodamp@example.com">hydrodamp developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hydrodamp_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
