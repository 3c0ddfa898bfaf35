<?xml version="1.0"?>
<package format="3">
  <name>dgvmsg</name>
  <version>1.0.0</version>
  <description>
    Messages of the FourDriver chassis (wire-compatible with the vendor's dgvmsg):
    DriverNode, DriverVelocity (/CtrlCmd) and Encounter, EncounterV (/DriverEncounterS).
  </description>
  <maintainer email="mctrlnode@example.com">MCtrlNode maintainers</maintainer>
  <license file="LICENSE">BSD-3-Clause</license>
  <url type="website">https://example.com/mctrlnode</url>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
