<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pm_dynamics</name>
  <version>0.1.0</version>
  <description>Real-time feedforward actuator forces for parallel manipulators (Gough-Stewart hexapods,
    Tricept-like and other lower-mobility mechanisms): inverse dynamics by the principle of virtual work
    with the classical or the improved limb kinematics model.</description>
  <maintainer email="maintainers@pm-dynamics.invalid">pm_dynamics maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- the optional compiled kernel (pm_dynamics/kernels): C99 against the Python headers -->
  <build_depend>python3-dev</build_depend>

  <!-- every module the package and its launch file import (test/test_package_xml.py checks the list) -->
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>

  <!-- what only the tests import or run -->
  <test_depend>python3-colcon-common-extensions</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
