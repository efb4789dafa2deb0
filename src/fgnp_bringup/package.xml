<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fgnp_bringup</name>
  <version>0.1.0</version>
  <description>Launch files of FGNP: a simulator and a controller in a namespace, with an
    optional recorder (for full ROS 2 installs, where launch is available).</description>
  <maintainer email="fgnp@example.org">FGNP developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fgnp_sim</exec_depend>
  <exec_depend>fgnp_controller</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
