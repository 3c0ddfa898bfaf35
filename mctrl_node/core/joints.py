"""Wheel joint velocity commands (a ros2_control hardware interface's) as side RPM.

No ROS here. A ``sensor_msgs/JointState`` command names wheel joints and gives each a
velocity in rad/s (positive = rolling forward, as ``joint_states`` counts); the
controller drives whole sides, so the two joints of a side must agree. A topic-based
ros2_control hardware interface (``joint_state_topic_hardware_interface``) publishes
every joint of its ``<ros2_control>`` block in one message.
"""
from __future__ import annotations

import math
from typing import List, NamedTuple, Sequence, Tuple

from . import chassis

#: How far the two joints of one side may differ before the node says so, rad/s (a
#: controller gives both the same value; 0.05 rad/s is ~0.1 % of the top speed).
SIDE_TOLERANCE = 0.05
#: The node's wheel topics, relative: commands in, states out.
COMMAND_TOPIC = "joint_commands"
STATE_TOPIC = "joint_states"
SIDE_NAMES = chassis.SIDE_NAMES
#: Each wheel's side in ``chassis.WHEELS`` order (LF RF LB RB): 0 left, 1 right.
SIDE_OF = chassis.SIDE_OF
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)


class JointCommand(NamedTuple):
    """One message read: each side's wheel velocity (rad/s), what to warn about
    (``(key, text)``, as ``intake``'s), and whether it is not to be obeyed."""

    sides: Tuple[float, float]
    warnings: List[Tuple[str, str]]
    rejected: bool = False


def motor_rpm(wheel_rad_s: float, gear_ratio: float) -> float:
    """Motor RPM for a wheel turning at ``wheel_rad_s``, through the gearbox."""
    return wheel_rad_s * gear_ratio * RPM_PER_RAD_S


def read(names: Sequence[str], velocities: Sequence[float],
         joint_names: Sequence[str]) -> JointCommand:
    """The per-side wheel velocity of one command; ``joint_names`` as the node's
    parameter (LF RF LB RB)."""
    if len(velocities) != len(names):
        return JointCommand((0.0, 0.0), [("joints", (
            "joint_commands: {} names but {} velocities: ignored (a velocity per named "
            "joint, rad/s)").format(len(names), len(velocities)))], rejected=True)
    given = dict(zip(names, velocities))
    if not all(math.isfinite(v) for v in given.values()):
        return JointCommand((0.0, 0.0), [("nonfinite", (
            "joint_commands: rejected a non-finite velocity ({})").format(
                ", ".join("{}={}".format(n, v) for n, v in given.items())))], rejected=True)
    warnings = []
    unknown = [n for n in names if n not in joint_names]
    if unknown:
        warnings.append(("joints", "joint_commands: ignoring joint(s) {} (the wheels are "
                         "{}: see joint_names)".format(unknown[:4], list(joint_names))))
    per_side: List[List[float]] = [[], []]
    for joint, side in zip(joint_names, SIDE_OF):
        if joint in given:
            per_side[side].append(given[joint])
    missing = [SIDE_NAMES[side] for side, values in enumerate(per_side) if not values]
    if missing:
        return JointCommand((0.0, 0.0), warnings + [("joints", (
            "joint_commands: names no joint of the {} wheels: ignored (the wheels are "
            "{}: see joint_names)").format(" and ".join(missing), list(joint_names)))],
            rejected=True)
    sides = []
    for side, values in enumerate(per_side):
        if max(values) - min(values) > SIDE_TOLERANCE:
            warnings.append(("disagree", (
                "joint_commands: the {} wheels differ ({}): the controller drives whole "
                "sides, using their mean").format(SIDE_NAMES[side], " vs ".join(
                    "{:.3f}".format(v) for v in values))))
        sides.append(sum(values) / len(values))
    return JointCommand((sides[0], sides[1]), warnings)
