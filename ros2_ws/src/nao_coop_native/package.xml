<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nao_coop_native</name>
  <version>0.1.0</version>
  <description>The compiled kernel of NAO's two cooperating arms (closure, dynamics, study paths, control cycle, integrator, torque distribution): one pybind11 module, nao_coop_native, that nao_coop_kinematics and nao_coop_dynamics import.</description>
  <maintainer email="maintainers@nao-coop.example.org">nao-coop maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>

  <!-- one pybind11 module against Pinocchio's C++ API and proxsuite's (header-only) -->
  <build_depend>pybind11-dev</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>proxsuite</build_depend>
  <depend>pinocchio</depend>
  <exec_depend>python3-numpy</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
