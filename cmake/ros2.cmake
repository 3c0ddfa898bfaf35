# The ROS 2 build (colcon, ament_cmake), included by CMakeLists.txt when ROS_VERSION=2.
# The same executables as on ROS 1, in lib/MCtrlNode/ where `ros2 run MCtrlNode` looks:
# scripts/MCtrlNode starts the rclpy node when ROS_VERSION is 2.
find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)
find_package(dgvmsg QUIET)
if(NOT dgvmsg_FOUND)
  get_filename_component(_parent "${CMAKE_CURRENT_SOURCE_DIR}" DIRECTORY)
  message(FATAL_ERROR
    "\n${PROJECT_NAME}: the message package 'dgvmsg' was not found.\n"
    "It lives inside this repository and colcon does not look inside a package, so link\n"
    "it into the workspace beside ${PROJECT_NAME}, then build again:\n"
    "    ln -s ${CMAKE_CURRENT_SOURCE_DIR}/dgvmsg ${_parent}/dgvmsg\n"
    "    colcon build\n")
endif()

ament_python_install_package(mctrl_node PACKAGE_DIR "${PROJECT_SOURCE_DIR}/mctrl_node")
install(PROGRAMS scripts/${PROJECT_NAME} scripts/mctrl-sim scripts/mctrl-tool scripts/mctrl-tour
  DESTINATION lib/${PROJECT_NAME})
install(DIRECTORY config docs launch rviz udev urdf DESTINATION share/${PROJECT_NAME})
ament_package()
