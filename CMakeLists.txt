cmake_minimum_required(VERSION 3.5)
project(MCtrlNode)

# One package for both ROS generations (REP 149): ROS 2's environment sets ROS_VERSION=2,
# and colcon builds this package with ament_cmake (package.xml's build_type).
#catkin_lint: ignore_once env_var
if("$ENV{ROS_VERSION}" STREQUAL "2")
  #catkin_lint: skip
  include(cmake/ros2.cmake)
  return()
endif()

find_package(catkin REQUIRED)

# dgvmsg sits inside this repository, and catkin does not look inside a package for
# another one: the workspace needs a link to it. Say so plainly instead of failing in
# find_package with a page of CMake text.
find_package(dgvmsg QUIET)
if(NOT dgvmsg_FOUND)
  message(FATAL_ERROR
    "\n${PROJECT_NAME}: the message package 'dgvmsg' was not found.\n"
    "It lives inside this repository and catkin does not look inside a package, so link\n"
    "it into the workspace beside ${PROJECT_NAME}, then build again:\n"
    "    ln -s ${CMAKE_CURRENT_SOURCE_DIR}/dgvmsg ${CMAKE_SOURCE_DIR}/dgvmsg\n"
    "    catkin_make\n")
endif()

catkin_python_setup()

catkin_package(CATKIN_DEPENDS dgvmsg rospy std_msgs)

catkin_install_python(
  PROGRAMS scripts/${PROJECT_NAME} scripts/mctrl-sim scripts/mctrl-tool scripts/mctrl-tour
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config docs launch rviz udev urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # view.launch names rviz, a test dependency only (a robot needs no RViz)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
  # The pytest suite (test/), as `catkin_make run_tests` and `catkin test` run it, with
  # JUnit XML in the test results folder. The command runs in the devel space's own
  # setup: the build's cached environment was taken before the first build created the
  # devel space's Python folder, so it lacks the generated dgvmsg messages.
  set(pytest_xml "${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-mctrl.xml")
  catkin_run_tests_target("pytest" "mctrl" "pytest-mctrl.xml"
    COMMAND ". ${CATKIN_DEVEL_PREFIX}/setup.sh && ${PYTHON_EXECUTABLE} -m pytest ${PROJECT_SOURCE_DIR}/test -p no:cacheprovider --junitxml=${pytest_xml}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
