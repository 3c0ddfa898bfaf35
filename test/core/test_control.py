"""The ros2_control block and the controllers' file agree with the node's settings."""
from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import yaml

from helpers import ROOT
from mctrl_node.core import control, description
from mctrl_node.core.settings import Settings, make_settings

#: Settings where every number differs from its default and from the others.
CHANGED = make_settings({"wheel_diameter": 0.31, "wheel_separation": 0.62,
                         "wheel_separation_multiplier": 1.4, "cmd_timeout": 0.35,
                         "max_linear_velocity": 0.9, "max_angular_velocity": 1.7,
                         "max_linear_acceleration": 0.6, "max_angular_acceleration": 2.2,
                         "odom_frame": "r1/odom", "base_frame": "r1/base_link",
                         "pose_covariance_diagonal": [1, 2, 3, 4, 5, 6],
                         "twist_covariance_diagonal": [6, 5, 4, 3, 2, 1],
                         "joint_names": ["a", "b", "c", "d"]}, {})


def block(text: str) -> ET.Element:
    found = ET.fromstring(text).findall("ros2_control")
    assert len(found) == 1
    return found[0]


def test_the_installed_controllers_file_is_the_one_the_defaults_make() -> None:
    with open(os.path.join(ROOT, "config", "diff_drive.ros2.yaml"), encoding="utf-8") as f:
        assert f.read() == control.controllers_yaml(Settings())


def test_the_block_names_the_hardware_its_topics_and_every_wheel() -> None:
    b = block(description.urdf(CHANGED, control="/robot1"))
    hw = b.find("hardware")
    assert hw.findtext("plugin") == "joint_state_topic_hardware_interface/JointStateTopicSystem"
    params = {p.get("name"): p.text for p in hw.findall("param")}
    assert params == {"joint_commands_topic": "/robot1/joint_commands",
                      "joint_states_topic": "/robot1/joint_states",
                      "trigger_joint_command_threshold": "-1"}   # publish every cycle
    assert [j.get("name") for j in b.findall("joint")] == ["a", "b", "c", "d"]
    for j in b.findall("joint"):
        assert [c.get("name") for c in j.findall("command_interface")] == ["velocity"]
        assert [c.get("name") for c in j.findall("state_interface")] == ["position",
                                                                         "velocity"]
    top = block(description.urdf(Settings(), control="/")).find("hardware")
    assert {p.text for p in top.findall("param")} >= {"/joint_commands", "/joint_states"}
    assert ET.fromstring(description.urdf(Settings())).find("ros2_control") is None


def test_every_controller_number_is_the_nodes() -> None:
    c = control.controllers(CHANGED)
    drive = c["/**/diff_drive_controller"]["ros__parameters"]
    assert drive["left_wheel_names"] == ["a", "c"] and drive["right_wheel_names"] == ["b", "d"]
    assert drive["wheel_separation"] == 0.62
    assert drive["wheel_separation_multiplier"] == 1.4
    assert drive["wheel_radius"] == 0.155
    assert drive["cmd_vel_timeout"] == 0.35
    assert (drive["odom_frame_id"], drive["base_frame_id"]) == ("r1/odom", "r1/base_link")
    assert drive["pose_covariance_diagonal"] == [1, 2, 3, 4, 5, 6]
    assert drive["twist_covariance_diagonal"] == [6, 5, 4, 3, 2, 1]
    assert drive["linear"]["x"] == {"max_velocity": 0.9, "min_velocity": -0.9,
                                    "max_acceleration": 0.6, "max_deceleration": -0.6}
    assert drive["angular"]["z"] == {"max_velocity": 1.7, "min_velocity": -1.7,
                                     "max_acceleration": 2.2, "max_deceleration": -2.2}
    assert drive["position_feedback"] and not drive["open_loop"]
    manager = c["/**/controller_manager"]["ros__parameters"]
    assert manager["diff_drive_controller"]["type"] == "diff_drive_controller/DiffDriveController"
    assert manager["update_rate"] > 1.0 / CHANGED.cmd_timeout      # never times the node out
    node = c["/**/MCtrlNode"]["ros__parameters"]
    assert node == {"publish_odom": False, "publish_tf": False}    # one odom -> base_link


def test_a_limit_of_zero_is_no_limit_for_the_controller_too() -> None:
    s = make_settings({"max_linear_velocity": 0.0, "max_angular_acceleration": 0.0}, {})
    drive = control.controllers(s)["/**/diff_drive_controller"]["ros__parameters"]
    assert set(drive["linear"]["x"]) == {"max_acceleration", "max_deceleration"}
    assert set(drive["angular"]["z"]) == {"max_velocity", "min_velocity"}


def test_the_file_is_yaml_a_ros2_node_reads() -> None:
    data = yaml.safe_load(control.controllers_yaml(CHANGED))
    assert all(set(section) == {"ros__parameters"} for section in data.values())
