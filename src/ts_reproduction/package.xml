<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ts_reproduction</name>
  <version>0.1.0</version>
  <description>Representation and reproduction for task-space imitation: time-indexed GMM with a fast BIC heuristic, GMR, attractor-based trajectory generation with a resolved-rate whole-body controller on a humanoid model, and gradient-based optimisation with the Task Blending Matrix.</description>
  <maintainer email="maintainers@ts-imitation.invalid">ts-imitation maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>example-robot-data</exec_depend>
  <exec_depend>ts_pool</exec_depend>
  <exec_depend>ts_selector</exec_depend>
  <exec_depend>ts_tracker</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
