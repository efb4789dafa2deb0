<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fgnp_sim</name>
  <version>0.1.0</version>
  <description>The MiroSot field simulator of FGNP: a pymunk core (differential-drive robot,
    ball, walls) and the sim node that serves it over ROS 2 in realtime or lockstep.</description>
  <maintainer email="fgnp@example.org">FGNP developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>fgnp_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- pymunk, mcap (bag recovery) and foxglove-sdk (the live view) have no Debian/Ubuntu
       package: their pip keys
       are in rosdep/fgnp.yaml at the repository root (rosbags' key is rosdep's own). -->
  <exec_depend>python3-pymunk-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
