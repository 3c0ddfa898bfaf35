cmake_minimum_required(VERSION 3.5)
project(dgvmsg)

# One package for both ROS generations (REP 149): ROS 2's environment sets ROS_VERSION=2.
#catkin_lint: ignore_once env_var
if("$ENV{ROS_VERSION}" STREQUAL "2")
  #catkin_lint: skip
  # rosidl takes lower-case field names only: ros2/msg holds the same messages with
  # vrpm, vspeed and driv_status; mapping_rules.yaml pairs them for ros1_bridge.
  find_package(ament_cmake REQUIRED)
  find_package(rosidl_default_generators REQUIRED)
  find_package(std_msgs REQUIRED)
  find_package(builtin_interfaces REQUIRED)
  rosidl_generate_interfaces(${PROJECT_NAME}
    "${CMAKE_CURRENT_SOURCE_DIR}/ros2:msg/DriverNode.msg"
    "${CMAKE_CURRENT_SOURCE_DIR}/ros2:msg/DriverVelocity.msg"
    "${CMAKE_CURRENT_SOURCE_DIR}/ros2:msg/Encounter.msg"
    "${CMAKE_CURRENT_SOURCE_DIR}/ros2:msg/EncounterV.msg"
    "${CMAKE_CURRENT_SOURCE_DIR}/ros2:msg/MotionState.msg"
    DEPENDENCIES std_msgs builtin_interfaces)
  install(FILES mapping_rules.yaml DESTINATION share/${PROJECT_NAME})
  ament_export_dependencies(rosidl_default_runtime)
  ament_package()
  return()
endif()

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(
  FILES
  DriverNode.msg
  DriverVelocity.msg
  Encounter.msg
  EncounterV.msg
  MotionState.msg
)

generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
