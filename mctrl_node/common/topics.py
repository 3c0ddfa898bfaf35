"""The node's topic names, in and out, the same on both ROS generations.

Relative names resolve in the node's namespace (``odom`` is ``/robot1/odom`` there);
``/tf`` is absolute, as tf's listeners expect. ``odom`` and ``/tf`` are absent when
``publish_odom`` and ``publish_tf`` are false.
"""
from __future__ import annotations

from ..core import joints

# --- in: commands -----------------------------------------------------------------------
CTRLCMD = "CtrlCmd"
CMD_VEL = "cmd_vel"
JOINT_COMMANDS = joints.COMMAND_TOPIC

# --- out: state -------------------------------------------------------------------------
ENCOUNTERS = "DriverEncounterS"
ODOM, JOINTS, TF, BATTERY = "odom", joints.STATE_TOPIC, "/tf", "battery"
TEMPERATURE, HUMIDITY = "temperature", "humidity"
DIAGNOSTICS = "/diagnostics"
MOTION_STATE = "motion_state"
