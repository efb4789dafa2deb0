<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fgnp_controller</name>
  <version>0.1.0</version>
  <description>The GNP controller of FGNP: genome format and interpreter, judgement and
    processing nodes, and the pre-trained Fuzzy-RL ball-pursuit node.</description>
  <maintainer email="fgnp@example.org">FGNP developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>fgnp_msgs</exec_depend>
  <exec_depend>fgnp_sim</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>python3-jsonschema</exec_depend>
  <exec_depend>python3-fastjsonschema</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
