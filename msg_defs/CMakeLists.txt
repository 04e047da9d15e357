cmake_minimum_required(VERSION 3.16)
project(treadgait_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/GaitSolution.msg"
  "msg/ProtocolStatus.msg"
  "srv/SolveGait.srv"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

include(cmake/pip_wheels_python_includes.cmake)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
