cmake_minimum_required(VERSION 3.0.2)
project(MCtrlNode)

find_package(catkin REQUIRED)

# dgvmsg sits inside this repository, and catkin does not look inside a package for
# another one: the workspace needs a link to it. Say so plainly instead of failing in
# find_package with a page of CMake text.
find_package(dgvmsg QUIET)
if(NOT dgvmsg_FOUND)
  message(FATAL_ERROR
    "\nMCtrlNode: the message package 'dgvmsg' was not found.\n"
    "It lives inside this repository and catkin does not look inside a package, so link\n"
    "it into the workspace beside MCtrlNode, then build again:\n"
    "    ln -s ${CMAKE_CURRENT_SOURCE_DIR}/dgvmsg ${CMAKE_SOURCE_DIR}/dgvmsg\n"
    "    catkin_make\n")
endif()

catkin_python_setup()

catkin_package(CATKIN_DEPENDS dgvmsg rospy std_msgs)

catkin_install_python(
  PROGRAMS scripts/MCtrlNode scripts/mctrl-sim scripts/mctrl-tool
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
