<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypenamespace="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hydrodamp_second_plant</name>
  <version>0.1.0</version>
  <description>A boom of another structure than the suite's models (open-centre valve with notched, per-edge metering and load checks, pilot hysteresis, hoses with resistance and distributed compliance, stick-slip friction, a second structural mode), written without the suite's physics: the machine the suite is proved on.</description>
  <maintainer email="hydrodamp@example.com">hydrodamp developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>hydrodamp_common</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
