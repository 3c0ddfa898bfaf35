<?xml version="1.0"?>
<package format="3">
  <!-- The name is not lower case (catkin warns): kept, launch files say pkg="MCtrlNode". -->
  <name>MCtrlNode</name>
  <version>1.0.0</version>
  <description>
    ROS 1 driver for the FourDriver four-wheel skid-steer chassis (STM32F407 motion
    controller on a serial port). A drop-in replacement for the vendor's MCtrlNode:
    /CtrlCmd in, /DriverEncounterS out, same command line. Ships a controller emulator.
  </description>
  <maintainer email="mctrlnode@example.com">MCtrlNode maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>dgvmsg</build_depend>
  <exec_depend>dgvmsg</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-serial</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
