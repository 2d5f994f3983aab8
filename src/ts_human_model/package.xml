<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ts_human_model</name>
  <version>0.1.0</version>
  <description>49-DOF human body model (Pinocchio), marker IK, effort and discomfort (eqs. 9-13), C3D/TSV import and the kinetic criterion for automatic task-space selection.</description>
  <maintainer email="maintainers@ts-imitation.invalid">ts-imitation maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ts_rosbag</exec_depend>
  <exec_depend>ts_tracker</exec_depend>
  <exec_depend>ts_pool</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
