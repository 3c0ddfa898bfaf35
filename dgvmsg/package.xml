<?xml version="1.0"?>
<package format="3">
  <name>dgvmsg</name>
  <version>1.1.0</version>
  <description>
    Messages of the FourDriver chassis (wire-compatible with the vendor's dgvmsg):
    DriverNode, DriverVelocity (/CtrlCmd) and Encounter, EncounterV (/DriverEncounterS).
    ROS 1 and ROS 2 (REP 149 conditions); on ROS 2 the field names are lower case, and
    mapping_rules.yaml pairs the two for ros1_bridge.
  </description>
  <maintainer email="mctrlnode@example.com">MCtrlNode maintainers</maintainer>
  <license file="LICENSE">BSD-3-Clause</license>
  <url type="website">https://example.com/mctrlnode</url>

  <buildtool_depend condition="$ROS_VERSION != 2">catkin</buildtool_depend>
  <build_depend condition="$ROS_VERSION != 2">message_generation</build_depend>
  <exec_depend condition="$ROS_VERSION != 2">message_runtime</exec_depend>

  <buildtool_depend condition="$ROS_VERSION == 2">ament_cmake</buildtool_depend>
  <buildtool_depend condition="$ROS_VERSION == 2">rosidl_default_generators</buildtool_depend>
  <depend condition="$ROS_VERSION == 2">builtin_interfaces</depend>
  <exec_depend condition="$ROS_VERSION == 2">rosidl_default_runtime</exec_depend>
  <member_of_group condition="$ROS_VERSION == 2">rosidl_interface_packages</member_of_group>

  <depend>std_msgs</depend>

  <export>
    <!-- catkin first: catkin_make_isolated takes the first build_type, whatever its
         condition -->
    <build_type condition="$ROS_VERSION != 2">catkin</build_type>
    <build_type condition="$ROS_VERSION == 2">ament_cmake</build_type>
    <ros1_bridge mapping_rules="mapping_rules.yaml"/>
  </export>
</package>
