<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hydrodamp_tuner</name>
  <version>0.1.0</version>
  <description>Extremum-seeking, non-model-based tuner of the damping controller's gain schedule.</description>
  <maintainer email="hydrodamp@example.com">hydrodamp developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hydrodamp_bags</exec_depend>
  <exec_depend>hydrodamp_common</exec_depend>
  <exec_depend>hydrodamp_controller</exec_depend>
  <exec_depend>hydrodamp_plant</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
