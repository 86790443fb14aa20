<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nao_coop_dynamics</name>
  <version>0.1.0</version>
  <description>Closed-loop inverse and direct dynamics of NAO's two cooperating arms, the actuation-scheme study and the controller node.</description>
  <maintainer email="maintainers@nao-coop.example.org">nao-coop maintainers</maintainer>
  <license>Apache-2.0</license>

  <build_depend>python3-setuptools</build_depend>

  <!-- the compiled kernel: the module nao_coop_native -->
  <exec_depend>nao_coop_native</exec_depend>
  <exec_depend>nao_coop_kinematics</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>nao_coop_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-mcap</exec_depend>
  <exec_depend>python3-mujoco</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>python3-rosbags</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-imageio-ffmpeg</exec_depend>
  <exec_depend>proxsuite</exec_depend>
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
