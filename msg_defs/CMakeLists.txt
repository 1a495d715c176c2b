cmake_minimum_required(VERSION 3.20)
project(rail_adhesion_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

# The PyPI ros-* wheels export include directories of their build container; drop them.
include(cmake/fix_wheel_include_dirs.cmake)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/WheelContact.msg"
  "msg/SuspensionDeflection.msg"
  "msg/TrackPosition.msg"
  "msg/GroundTruth.msg"
  "msg/CreepForceEstimate.msg"
  "msg/AdhesionState.msg"
  "msg/AdhesionEvent.msg"
  "msg/StreamStatus.msg"
  "msg/AxleSpeed.msg"
  "msg/ReferenceSpeed.msg"
  "msg/TractionDemand.msg"
  "msg/AxleLoad.msg"
  "msg/TrackEstimate.msg"
  "msg/SuspensionIdentification.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
