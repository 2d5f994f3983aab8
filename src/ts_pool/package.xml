<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ts_pool</name>
  <version>0.1.0</version>
  <description>Task-space pool: demonstration segmentation, uniform resampling with gap handling, the task-space maps A.1-A.5 of Table I (named and role-based), conflict detection by predefined groups and by the stacked task Jacobian row rank, and the pool node.</description>
  <maintainer email="maintainers@ts-imitation.invalid">ts-imitation maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>ts_tracker</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
