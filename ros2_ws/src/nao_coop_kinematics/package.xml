<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nao_coop_kinematics</name>
  <version>0.1.0</version>
  <description>Model and closed-chain kinematics of NAO's two cooperating arms (pure core), the nao-coop CLI and the kinematics node.</description>
  <maintainer email="maintainers@nao-coop.example.org">nao-coop maintainers</maintainer>
  <license>Apache-2.0</license>

  <build_depend>python3-setuptools</build_depend>

  <!-- the compiled closure: the module nao_coop_native -->
  <exec_depend>nao_coop_native</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>nao_coop_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>xacro</exec_depend>
  <!-- the shipped robot descriptions' URDFs and meshes (found through its files, not imported) -->
  <exec_depend>example-robot-data</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
