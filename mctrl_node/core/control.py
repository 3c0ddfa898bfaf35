"""The ros2_control path, made from the node's settings: the model's ``<ros2_control>``
block and the controllers' parameter file.

No ROS here. The node stands in for the hardware: ros-controls' topic-based hardware
interface (``joint_state_topic_hardware_interface``) publishes the wheel velocity
commands on the node's ``joint_commands`` and reads its ``joint_states``;
``diff_drive_controller`` turns the stamped ``cmd_vel`` into those commands and owns
odometry and ``odom -> base_link``, so the node's own are off (docs/ros2.md,
"ros2_control"). The numbers are the node's, so the controller and the node cannot
disagree; ``config/diff_drive.ros2.yaml`` is the file for the defaults.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any, Dict, List

from . import joints
from .settings import NODE_NAME, Settings

#: The hardware interface's plugin (formerly topic_based_ros2_control/TopicBasedSystem).
HARDWARE_PLUGIN = "joint_state_topic_hardware_interface/JointStateTopicSystem"
#: The block's name: the hardware component controller_manager lists.
HARDWARE_NAME = "FourDriverChassis"
#: Publish the command every cycle: by default the interface stops publishing while the
#: joints' velocities equal their commands (a steady cruise), and the node's command
#: timeout would then stop the robot.
COMMAND_THRESHOLD = -1
CONTROLLER = "diff_drive_controller"
BROADCASTER = "joint_state_broadcaster"
CONTROLLER_TYPES = {CONTROLLER: "diff_drive_controller/DiffDriveController",
                    BROADCASTER: "joint_state_broadcaster/JointStateBroadcaster"}
#: controller_manager's cycle, Hz: one command to the node per cycle.
UPDATE_RATE = 50
#: Sections for the node of that name in any namespace, as rcl matches ``/**/name``.
ANY_NAMESPACE = "/**/"


def topic(namespace: str, name: str) -> str:
    """The absolute name of the node's relative topic ``name`` in ``namespace``."""
    ns = namespace.strip("/")
    return "/" + (ns + "/" if ns else "") + name


def hardware_block(robot: ET.Element, s: Settings, namespace: str = "") -> None:
    """Append the ``<ros2_control>`` block: the four wheel joints, velocity command,
    position and velocity state; the node's topics in ``namespace``."""
    block = ET.SubElement(robot, "ros2_control", name=HARDWARE_NAME, type="system")
    hardware = ET.SubElement(block, "hardware")
    ET.SubElement(hardware, "plugin").text = HARDWARE_PLUGIN
    for name, value in (("joint_commands_topic", topic(namespace, joints.COMMAND_TOPIC)),
                        ("joint_states_topic", topic(namespace, joints.STATE_TOPIC)),
                        ("trigger_joint_command_threshold", str(COMMAND_THRESHOLD))):
        ET.SubElement(hardware, "param", name=name).text = value
    for joint in s.joint_names:
        el = ET.SubElement(block, "joint", name=joint)
        ET.SubElement(el, "command_interface", name="velocity")
        ET.SubElement(el, "state_interface", name="position")
        ET.SubElement(el, "state_interface", name="velocity")


def sides(s: Settings) -> Dict[str, List[str]]:
    """The wheel joints of each side, front first."""
    out: Dict[str, List[str]] = {name: [] for name in joints.SIDE_NAMES}
    for joint, side in zip(s.joint_names, joints.SIDE_OF):
        out[joints.SIDE_NAMES[side]].append(joint)
    return out


def limits(max_velocity: float, max_acceleration: float) -> Dict[str, float]:
    """diff_drive_controller's limits of one axis; a limit of 0 (none) is left out, so
    the controller's default (NaN, no limit) holds."""
    out: Dict[str, float] = {}
    if max_velocity > 0:
        out.update(max_velocity=max_velocity, min_velocity=-max_velocity)
    if max_acceleration > 0:
        out.update(max_acceleration=max_acceleration, max_deceleration=-max_acceleration)
    return out


def controllers(s: Settings) -> Dict[str, Any]:
    """controller_manager's, diff_drive_controller's, joint_state_broadcaster's and the
    node's sections of the parameter file, for the node's settings."""
    wheels = sides(s)
    drive = {
        "left_wheel_names": wheels["left"], "right_wheel_names": wheels["right"],
        "wheel_separation": s.wheel_separation,
        "wheel_separation_multiplier": s.wheel_separation_multiplier,
        "wheel_radius": s.wheel_diameter / 2.0,
        "left_wheel_radius_multiplier": s.left_wheel_radius_multiplier,
        "right_wheel_radius_multiplier": s.right_wheel_radius_multiplier,
        "odom_frame_id": s.odom_frame, "base_frame_id": s.base_frame,
        "pose_covariance_diagonal": list(s.pose_covariance_diagonal),
        "twist_covariance_diagonal": list(s.twist_covariance_diagonal),
        "open_loop": False, "position_feedback": True, "enable_odom_tf": s.publish_tf,
        "cmd_vel_timeout": s.cmd_timeout, "publish_rate": float(UPDATE_RATE),
        "linear": {"x": limits(s.max_linear_velocity, s.max_linear_acceleration)},
        "angular": {"z": limits(s.max_angular_velocity, s.max_angular_acceleration)},
    }
    manager: Dict[str, Any] = {"update_rate": UPDATE_RATE}
    manager.update({name: {"type": kind} for name, kind in CONTROLLER_TYPES.items()})
    return {
        ANY_NAMESPACE + "controller_manager": {"ros__parameters": manager},
        ANY_NAMESPACE + CONTROLLER: {"ros__parameters": drive},
        # joint_states has one publisher, the node (the hardware reads it there)
        ANY_NAMESPACE + BROADCASTER: {"ros__parameters": {"use_local_topics": True}},
        ANY_NAMESPACE + NODE_NAME: {"ros__parameters": {"publish_odom": False,
                                                        "publish_tf": False}},
    }


HEADER = """\
# ros2_control for the FourDriver chassis: controller_manager, diff_drive_controller,
# joint_state_broadcaster, and MCtrlNode's own odometry and TF off (the controller owns
# them). Made by `mctrl-tool controllers` from the MCtrlNode parameters: make it again
# from your parameter file when you change the wheels (docs/ros2.md, "ros2_control").
# launch/control.launch.xml loads it into ros2_control_node and MCtrlNode.
"""


def controllers_yaml(s: Settings) -> str:
    """The parameter file's text (YAML) for the node's settings."""
    import yaml
    return HEADER + yaml.safe_dump(
        controllers(s), default_flow_style=None, sort_keys=False, width=90)
