<?xml version="1.0"?>
<!--
  The node suite on the simulated arms, in real time: `ros2 launch nao_coop_dynamics suite.launch.xml`
  on a full ROS 2 install, or `nao-coop up` here (the launch wheels are not on PyPI: nao-coop up
  reads this same file, tools/launch_file.py). Ctrl-C stops every node.

  The driver and the controller run in one process (control_loop), as ros2_control runs a
  controller beside its hardware interface; the recorder is off unless record:=true.

  robot:=NAME|FILE runs every node on a described pair (config/robots/NAME.yaml, or your own
  description file), with the URDF's joint names on every message; the default, nao_t14, is the
  paper's NAO. config/suite.yaml serves every robot: NAO's own values are the nodes' defaults.
-->
<launch>
  <arg name="robot" default="nao_t14" description="the robot: nao_t14 (the paper's NAO) or a description's name (config/robots/NAME.yaml) or file"/>
  <arg name="params" default="$(env NAO_COOP_CONFIG)/suite.yaml" description="the suite's parameter file"/>
  <arg name="engine" default="mujoco" description="the simulated arms: mujoco or exact"/>
  <arg name="friction_feedforward" default="true" description="the controller feeds the joint losses forward: true for mujoco (and the arms), false for exact (it has none)"/>
  <arg name="scene" default="true" description="the scene node (markers for Foxglove and RViz)"/>
  <arg name="record" default="false" description="record every topic to a bag"/>
  <arg name="bag" default="bags/up" description="the recorder's bag directory (new or empty)"/>

  <node pkg="nao_coop_dynamics" exec="recorder" if="$(var record)">
    <param from="$(var params)"/>
    <param name="robot" value="$(var robot)"/>
    <param name="output" value="$(var bag)"/>
  </node>
  <node pkg="nao_coop_dynamics" exec="scheme_manager">
    <param from="$(var params)"/>
    <param name="robot" value="$(var robot)"/>
  </node>
  <node pkg="nao_coop_kinematics" exec="kinematics">
    <param from="$(var params)"/>
    <param name="robot" value="$(var robot)"/>
  </node>
  <node pkg="nao_coop_kinematics" exec="scene" if="$(var scene)">
    <param from="$(var params)"/>
    <param name="robot" value="$(var robot)"/>
  </node>
  <node pkg="nao_coop_dynamics" exec="control_loop">
    <param from="$(var params)"/>
    <param name="robot" value="$(var robot)"/>
    <param name="engine" value="$(var engine)"/>
    <param name="friction_feedforward" value="$(var friction_feedforward)"/>
  </node>
</launch>
