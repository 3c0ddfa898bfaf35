<?xml version="1.0"?>
<package format="3">
  <!-- The name is not lower case (catkin warns): kept, launch files say pkg="MCtrlNode". -->
  <name>MCtrlNode</name>
  <version>1.1.0</version>
  <description>
    Driver for the FourDriver four-wheel skid-steer chassis (STM32F407 motion controller
    on a serial port). A drop-in replacement for the vendor's MCtrlNode: /CtrlCmd in,
    /DriverEncounterS out, same command line; cmd_vel, odometry, battery and diagnostics
    beside them. Ships a controller emulator and field tools.
  </description>
  <maintainer email="mctrlnode@example.com">MCtrlNode maintainers</maintainer>
  <license file="LICENSE">BSD-3-Clause</license>
  <url type="website">https://example.com/mctrlnode</url>
  <url type="repository">https://example.com/mctrlnode.git</url>
  <url type="bugtracker">https://example.com/mctrlnode/issues</url>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>dgvmsg</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-serial</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rosbash</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosparam</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
</package>
