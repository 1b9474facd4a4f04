cmake_minimum_required(VERSION 3.16)
project(marsis_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AttitudeState.msg"
  "msg/WheelState.msg"
  "msg/WheelTorqueCommand.msg"
  "msg/DisturbanceTorque.msg"
  "msg/BoomState.msg"
  "msg/OrbitState.msg"
  "msg/AdcsStatus.msg"
  "msg/RecorderStatus.msg"
  "msg/Event.msg"
  "msg/StateSample.msg"
  "msg/StarTrackerMeasurement.msg"
  "msg/SunSensorMeasurement.msg"
  "msg/SensorFrame.msg"
  "msg/AttitudeEstimate.msg"
  "msg/ThrusterState.msg"
  "msg/Housekeeping.msg"
  "srv/Telecommand.srv"
  "action/Slew.action"
  DEPENDENCIES std_msgs geometry_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
