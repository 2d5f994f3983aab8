<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ts_selector</name>
  <version>0.1.0</version>
  <description>Task space selector: variance criterion by multi-dimensional DTW, attention criterion, the criterion interface, selection under conflicts, time-continuous fitness and the Task Blending Matrix (eq. 7/8), the selector node and the offline ts_select command.</description>
  <maintainer email="maintainers@ts-imitation.invalid">ts-imitation maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ts_pool</exec_depend>
  <exec_depend>ts_tracker</exec_depend>
  <exec_depend>ts_human_model</exec_depend>
  <exec_depend>ts_rosbag</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
