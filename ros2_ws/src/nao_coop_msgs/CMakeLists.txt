cmake_minimum_required(VERSION 3.16)
project(nao_coop_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ActuationScheme.msg"
  "msg/ClosedChainState.msg"
  "msg/SchemeInfo.msg"
  "msg/EffortCommand.msg"
  "msg/ControllerStatus.msg"
  "msg/KinematicsStatus.msg"
  "msg/MotorHealth.msg"
  "srv/SetScheme.srv"
  "srv/ListSchemes.srv"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
