"""The chassis as a URDF, made from the node's own settings.

No ROS here. The wheel radius and the distance between the sides are the ones the
odometry and the cmd_vel kinematics use, so the model in RViz and the odometry cannot
disagree; wheelbase, wheel width and body size only shape the picture. ``mctrl-tool
urdf`` prints the model (the launch files run it), ``urdf/fourdriver.urdf`` is it for the
defaults, and ``disagreements`` tells a node whether a description it is given fits.

Frames (REP 103/105/120): the root is the node's ``base_frame`` (``base_link``), on the
ground midway between the four contact points, x forward, y left, as odometry moves it;
``base_footprint`` is its fixed child at the same place, for tools that expect one; each
wheel is a continuous joint on its axle, named as in ``~joint_names``, turning about +y
(positive = rolling forward, as the joint positions of ``joint_states`` count).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Dict, List, NamedTuple, Optional, Tuple

from . import chassis
from .control import hardware_block
from .settings import Settings

MODEL_NAME = "fourdriver"
FOOTPRINT = "base_footprint"
JOINT_SUFFIX = "_joint"
BODY_RGBA = "0.93 0.55 0.13 1"        # orange, as the vendor paints it
WHEEL_RGBA = "0.12 0.12 0.12 1"
MARK_RGBA = "0.9 0.9 0.9 1"           # the bar across each wheel that shows it turning
MARK_THICKNESS = 0.03                 # m
MARK_SPAN = 0.9                       # of the wheel diameter
MARK_STANDOUT = 1.04                  # of the wheel width: the bar shows on both faces
#: How far a given description may differ from the settings before the node says so, m.
TOLERANCE = 0.002
#: Each wheel's place in ``chassis.WHEELS`` order: +1 front / left, -1 rear / right.
SIDES = {"LF": (1, 1), "RF": (1, -1), "LB": (-1, 1), "RB": (-1, -1)}


class Wheel(NamedTuple):
    """One wheel of the model: its joint, its link and its axle's place in base_link."""

    joint: str
    link: str
    xyz: Tuple[float, float, float]


def link_of(joint: str) -> str:
    """The wheel's link name for its joint name: ``front_left_wheel_joint`` ->
    ``front_left_wheel``."""
    if joint.endswith(JOINT_SUFFIX) and len(joint) > len(JOINT_SUFFIX):
        return joint[:-len(JOINT_SUFFIX)]
    return joint + "_link"


def wheels(s: Settings, frame_prefix: str = "") -> List[Wheel]:
    """The four wheels in ``chassis.WHEELS`` order, at the wheelbase and the separation."""
    radius = s.wheel_diameter / 2.0
    out = []
    for name, joint in zip(chassis.WHEELS, s.joint_names):
        fore, left = SIDES[name]
        out.append(Wheel(joint, frame_prefix + link_of(joint),
                         (fore * s.wheelbase / 2.0, left * s.wheel_separation / 2.0, radius)))
    return out


def urdf(s: Settings, frame_prefix: str = "", control: Optional[str] = None) -> str:
    """The model as URDF text. ``frame_prefix`` goes before every link but the root,
    which is ``s.base_frame`` as the node names it (give both the same prefix).
    ``control``: with the ``<ros2_control>`` block for a node in that namespace."""
    robot = ET.Element("robot", name=MODEL_NAME)
    for name, rgba in (("body", BODY_RGBA), ("tyre", WHEEL_RGBA), ("mark", MARK_RGBA)):
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=rgba)
    radius = s.wheel_diameter / 2.0
    body = ET.SubElement(robot, "link", name=s.base_frame)
    box = (s.body_length, s.body_width, s.body_height)
    _shape(body, "box", (0.0, 0.0, radius + s.body_height / 2.0), (0.0, 0.0, 0.0), "body",
           size=_xyz(box))
    if s.base_frame != frame_prefix + FOOTPRINT:
        ET.SubElement(robot, "link", name=frame_prefix + FOOTPRINT)
        _joint(robot, "base_footprint_joint", "fixed", s.base_frame, frame_prefix + FOOTPRINT,
               (0.0, 0.0, 0.0))
    upright = (math.pi / 2.0, 0.0, 0.0)      # a URDF cylinder stands on z; an axle is y
    for w in wheels(s, frame_prefix):
        link = ET.SubElement(robot, "link", name=w.link)
        _shape(link, "cylinder", (0.0, 0.0, 0.0), upright, "tyre",
               radius=_num(radius), length=_num(s.wheel_width))
        mark = (MARK_SPAN * s.wheel_diameter, MARK_STANDOUT * s.wheel_width, MARK_THICKNESS)
        _shape(link, "box", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "mark", collide=False,
               size=_xyz(mark))
        joint = _joint(robot, w.joint, "continuous", s.base_frame, w.link, w.xyz)
        ET.SubElement(joint, "axis", xyz="0 1 0")
    if control is not None:
        hardware_block(robot, s, control)
    _indent(robot)
    return ('<?xml version="1.0"?>\n<!-- {} chassis, made by mctrl-tool urdf from the '
            'MCtrlNode parameters -->\n'.format(MODEL_NAME)
            + ET.tostring(robot, encoding="unicode") + "\n")


def _shape(link: ET.Element, kind: str, xyz: Tuple[float, float, float],
           rpy: Tuple[float, float, float], material: str, collide: bool = True,
           **geometry: str) -> None:
    """A visual (and the same collision) of one primitive."""
    for tag in ("visual", "collision") if collide else ("visual",):
        el = ET.SubElement(link, tag)
        ET.SubElement(el, "origin", xyz=_xyz(xyz), rpy=_xyz(rpy))
        ET.SubElement(ET.SubElement(el, "geometry"), kind, geometry)
        if tag == "visual":
            ET.SubElement(el, "material", name=material)


def _joint(robot: ET.Element, name: str, kind: str, parent: str, child: str,
           xyz: Tuple[float, float, float]) -> ET.Element:
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_xyz(xyz), rpy="0 0 0")
    return joint


def _num(x: float) -> str:
    return "{:.9g}".format(x + 0.0)            # + 0.0: no "-0"


def _xyz(v: Tuple[float, float, float]) -> str:
    return " ".join(_num(x) for x in v)


def _indent(el: ET.Element, level: int = 0) -> None:
    """Two spaces per level (ET.indent is Python 3.9+)."""
    pad = "\n" + "  " * (level + 1)
    if len(el):
        el.text = pad
        for child in el:
            _indent(child, level + 1)
            child.tail = pad
        el[-1].tail = "\n" + "  " * level


# --- a description given to the node -----------------------------------------------------
class ModelError(ValueError):
    """Text that is not a URDF this module can read."""


def wheel_geometry(text: str, joint_names: Tuple[str, ...]) -> Dict[str, Tuple[
        Tuple[float, ...], Optional[float]]]:
    """For each named joint the model has: its origin and its child link's cylinder
    radius (None without one). Joints in other links' frames are not resolved."""
    try:
        robot = ET.fromstring(text)
    except ET.ParseError as err:
        raise ModelError("is not XML: {}".format(err)) from err
    if robot.tag != "robot":
        raise ModelError("is not a URDF (its root is <{}>)".format(robot.tag))
    links = {link.get("name"): link for link in robot.iter("link")}
    out = {}
    for joint in robot.iter("joint"):
        name = joint.get("name")
        if name not in joint_names:
            continue
        origin = joint.find("origin")
        xyz = _numbers(origin.get("xyz", "0 0 0") if origin is not None else "0 0 0", name)
        child = joint.find("child")
        cyl = None
        if child is not None and child.get("link") in links:
            cyl = links[child.get("link")].find("visual/geometry/cylinder")
        radius = _numbers(cyl.get("radius", ""), name)[0] if cyl is not None else None
        out[name] = (xyz, radius)
    return out


def _numbers(text: str, joint: str) -> Tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        values = ()
    if not values:
        raise ModelError("has a number that is not one at joint {}: {!r}".format(joint, text))
    return values


def disagreements(text: str, s: Settings) -> List[str]:
    """Where a description's wheels differ from what the odometry uses: one line each."""
    found = wheel_geometry(text, s.joint_names)
    lines = []
    for w in wheels(s):
        if w.joint not in found:
            lines.append("it has no joint {} (~joint_names)".format(w.joint))
            continue
        xyz, radius = found[w.joint]
        if len(xyz) == 3 and abs(abs(xyz[1]) * 2.0 - s.wheel_separation) > TOLERANCE:
            lines.append("{} is {:.3f} m from the other side, ~wheel_separation is {:.3f} m"
                         .format(w.joint, abs(xyz[1]) * 2.0, s.wheel_separation))
        if radius is not None and abs(radius * 2.0 - s.wheel_diameter) > TOLERANCE:
            lines.append("{}'s wheel is {:.3f} m across, ~wheel_diameter is {:.3f} m"
                         .format(w.joint, radius * 2.0, s.wheel_diameter))
    return lines
