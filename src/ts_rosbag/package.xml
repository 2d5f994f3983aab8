<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ts_rosbag</name>
  <version>0.1.0</version>
  <description>Reading and writing rosbag2 MCAP folders (raw CDR, QoS metadata, crash recovery) for the task-space selection workspace.</description>
  <maintainer email="maintainers@ts-imitation.invalid">ts-imitation maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>std_msgs</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
