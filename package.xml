<?xml version="1.0"?>
<package format="3">
  <!-- The name is not lower case (catkin warns): kept, launch files say pkg="MCtrlNode". -->
  <name>MCtrlNode</name>
  <version>1.5.0</version>
  <description>
    Driver for the FourDriver four-wheel skid-steer chassis (STM32F407 motion controller
    on a serial port), for ROS 1 and ROS 2. A drop-in replacement for the vendor's
    MCtrlNode: /CtrlCmd in, /DriverEncounterS out, same command line; cmd_vel, odometry,
    battery and diagnostics beside them. Ships a controller emulator and field tools.
  </description>
  <maintainer email="mctrlnode@example.com">MCtrlNode maintainers</maintainer>
  <license file="LICENSE">BSD-3-Clause</license>
  <url type="website">https://example.com/mctrlnode</url>
  <url type="repository">https://example.com/mctrlnode.git</url>
  <url type="bugtracker">https://example.com/mctrlnode/issues</url>

  <!-- One package for both ROS generations (REP 149): ROS 2's environment sets
       ROS_VERSION=2; Debian's ROS 1 may leave it unset, hence "!= 2" for ROS 1. -->
  <buildtool_depend condition="$ROS_VERSION != 2">catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_VERSION == 2">ament_cmake</buildtool_depend>
  <buildtool_depend condition="$ROS_VERSION == 2">ament_cmake_python</buildtool_depend>
  <depend>dgvmsg</depend>
  <depend>std_msgs</depend>
  <depend condition="$ROS_VERSION != 2">rospy</depend>
  <exec_depend condition="$ROS_VERSION != 2">rosgraph</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">roslaunch</exec_depend>
  <!-- mctrl-tool calibrate reads a reference pose topic with it -->
  <exec_depend condition="$ROS_VERSION != 2">rostopic</exec_depend>
  <!-- mctrl-tool plot reads a ROS 1 bag with it where rosbags (pip) is missing -->
  <exec_depend condition="$ROS_VERSION != 2">rosbag</exec_depend>
  <!-- make demo finds the installed parameter file with them -->
  <exec_depend condition="$ROS_VERSION != 2">python3-rospkg</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">ament_index_python</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">rclpy</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">rcl_interfaces</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">builtin_interfaces</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">lifecycle_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-serial</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- mctrl-tool writes parameter files with every other byte kept -->
  <exec_depend>python3-ruamel.yaml</exec_depend>
  <!-- mctrl-tool's fits (commission, calibrate) and its plot -->
  <exec_depend>python3-numpy</exec_depend>
  <!-- mctrl-tool calibrate's maximum likelihood and intervals of the odometry's noise -->
  <exec_depend>python3-scipy</exec_depend>
  <!-- mctrl-tool's figures: plot's PNG and page, the commissioning report (the node never
       imports it) -->
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- the launch files start it with the model (robot_state_publisher:=false does not) -->
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend condition="$ROS_VERSION != 2">roslaunch</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosbag</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosbash</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosnode</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosparam</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosservice</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rostopic</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosunit</test_depend>
  <!-- view.launch's RViz, checked headless; a robot needs none of these -->
  <test_depend condition="$ROS_VERSION != 2">rviz</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <!-- catkin first: catkin_make_isolated takes the first build_type, whatever its
         condition -->
    <build_type condition="$ROS_VERSION != 2">catkin</build_type>
    <build_type condition="$ROS_VERSION == 2">ament_cmake</build_type>
  </export>
</package>
