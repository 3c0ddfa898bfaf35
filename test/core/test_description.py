"""The chassis model: made from the settings, so the picture follows the odometry."""
from __future__ import annotations

import dataclasses
import math
import os
import xml.etree.ElementTree as ET

import pytest

from helpers import ROOT
from mctrl_node.core import chassis, description, kinematics, settings
from mctrl_node.core.settings import Settings


def joints(text: str) -> dict:
    robot = ET.fromstring(text)
    return {j.get("name"): j for j in robot.iter("joint")}


def test_the_installed_model_is_the_one_the_defaults_make() -> None:
    with open(os.path.join(ROOT, "urdf", "fourdriver.urdf"), encoding="utf-8") as f:
        assert f.read() == description.urdf(Settings())


def test_the_wheels_sit_where_the_odometry_puts_them() -> None:
    s = Settings()
    robot = ET.fromstring(description.urdf(s))
    js = joints(description.urdf(s))
    assert [j for j in js if j != "base_footprint_joint"] == list(s.joint_names)
    geo = kinematics.Geometry()
    for name, joint in zip(chassis.WHEELS, s.joint_names):
        j = js[joint]
        assert j.get("type") == "continuous" and j.find("axis").get("xyz") == "0 1 0"
        assert j.find("parent").get("link") == s.base_frame
        x, y, z = (float(v) for v in j.find("origin").get("xyz").split())
        assert x == pytest.approx(s.wheelbase / 2 * (1 if name[1] == "F" else -1))
        assert y == pytest.approx(geo.wheel_separation / 2 * (1 if name[0] == "L" else -1))
        assert z == pytest.approx(geo.wheel_diameter / 2)       # the axle over the ground
        link = next(k for k in robot.iter("link") if k.get("name") == j.find("child").get("link"))
        cyl = link.find("visual/geometry/cylinder")
        assert float(cyl.get("radius")) * 2 == pytest.approx(geo.wheel_diameter)
        assert float(cyl.get("length")) == pytest.approx(s.wheel_width)
    body = next(k for k in robot.iter("link") if k.get("name") == s.base_frame)
    size = [float(v) for v in body.find("visual/geometry/box").get("size").split()]
    assert size == pytest.approx([s.body_length, s.body_width, s.body_height])
    assert js["base_footprint_joint"].find("child").get("link") == "base_footprint"


def test_changed_measurements_change_the_model_and_nothing_else_is_needed() -> None:
    s = settings.make_settings({"wheel_diameter": 0.3, "wheel_separation": 0.62,
                                "wheelbase": 0.55}, {})
    js = joints(description.urdf(s))
    assert js["front_left_wheel_joint"].find("origin").get("xyz") == "0.275 0.31 0.15"
    assert js["rear_right_wheel_joint"].find("origin").get("xyz") == "-0.275 -0.31 0.15"
    assert description.disagreements(description.urdf(s), s) == []
    assert len(description.disagreements(description.urdf(Settings()), s)) == 8  # 4 x 2


def test_joint_names_and_frames_follow_the_parameters() -> None:
    s = dataclasses.replace(Settings(), base_frame="robot1/base_link",
                            joint_names=("a_joint", "b_joint", "c", "d"))
    text = description.urdf(s, frame_prefix="robot1/")
    links = [k.get("name") for k in ET.fromstring(text).iter("link")]
    assert links == ["robot1/base_link", "robot1/base_footprint", "robot1/a", "robot1/b",
                     "robot1/c_link", "robot1/d_link"]
    assert list(joints(text)) == ["base_footprint_joint", "a_joint", "b_joint", "c", "d"]
    # a base frame named base_footprint is the root itself: no second one
    s = dataclasses.replace(Settings(), base_frame="base_footprint")
    assert [k.get("name") for k in ET.fromstring(description.urdf(s)).iter("link")][:2] == \
        ["base_footprint", "front_left_wheel"]


def test_the_wheel_mark_turns_with_the_wheel_and_no_number_is_negative_zero() -> None:
    text = description.urdf(Settings())
    assert "-0 " not in text and "-0\"" not in text
    wheel = next(k for k in ET.fromstring(text).iter("link")
                 if k.get("name") == "front_left_wheel")
    visuals = wheel.findall("visual")
    assert [v.find("material").get("name") for v in visuals] == ["tyre", "mark"]
    assert float(visuals[0].find("origin").get("rpy").split()[0]) == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("text, why", [
    ("not xml <", "not XML"), ("<sdf/>", "not a URDF"),
    ('<robot><joint name="rear_left_wheel_joint"><origin xyz="0 a 0"/></joint></robot>',
     "not one at joint rear_left_wheel_joint"),
    ('<robot><link name="w"><visual><geometry><cylinder/></geometry></visual></link>'
     '<joint name="rear_left_wheel_joint"><child link="w"/></joint></robot>', "not one")])
def test_a_description_that_is_not_a_urdf_is_refused(text: str, why: str) -> None:
    with pytest.raises(description.ModelError, match=why):
        description.disagreements(text, Settings())


def test_a_model_without_the_wheel_joints_says_so() -> None:
    lines = description.disagreements("<robot name='x'><link name='base_link'/></robot>",
                                      Settings())
    assert lines == ["it has no joint {} (~joint_names)".format(j)
                     for j in Settings().joint_names]
