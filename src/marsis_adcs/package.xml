<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>marsis_adcs</name>
  <version>0.2.0</version>
  <description>Flight software emulator: attitude control law, reaction-wheel allocation and the ADCS node. Meets the simulator only through marsis_msgs.</description>
  <maintainer email="marsis@example.invalid">MARSIS simulator team</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>marsis_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
