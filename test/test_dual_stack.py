"""One repository, two ROS generations: package.xml conditions (REP 149), the ROS 2
dgvmsg definitions and their ros1_bridge rules, the ROS 2 parameter file and launch
files. ROS-free: `make test` and `make test-ros2` both run it."""
from __future__ import annotations

import os
import re
import shlex
import xml.etree.ElementTree as ET
from typing import Dict, List, Set, Tuple

import pytest
import yaml

from helpers import ROOT
from mctrl_node.core import settings

#: The ROS 2 definitions (rosidl takes lower-case field names only).
ROS2_FIELDS = {
    "DriverNode": [("string", "name"), ("int32", "add"), ("int32", "vrpm"), ("float64", "vspeed")],
    "DriverVelocity": [("DriverNode[]", "driver")],
    "Encounter": [("std_msgs/Header", "header"), ("int32", "devadd"),
                  ("builtin_interfaces/Time", "now"), ("uint32", "encounter"),
                  ("uint16", "driv_status")],
    "EncounterV": [("Encounter[]", "cnt")],
}
INSTALLED = ("MCtrlNode", "mctrl-sim", "mctrl-tool")


def msg_fields(path: str) -> List[Tuple[str, str]]:
    out = []
    for line in open(path, encoding="utf-8"):
        line = line.split("#", 1)[0].strip()
        if line:
            kind, name = line.split()[:2]
            out.append((kind, name))
    return out


def deps(package_xml: str, ros_version: str) -> Dict[str, Set[str]]:
    """The dependencies by tag that catkin_pkg keeps for ROS_VERSION=ros_version."""
    from catkin_pkg.package import parse_package
    pkg = parse_package(package_xml)
    pkg.evaluate_conditions({"ROS_VERSION": ros_version})
    out: Dict[str, Set[str]] = {}
    for tag in ("buildtool_depends", "build_depends", "exec_depends", "test_depends"):
        out[tag] = {d.name for d in getattr(pkg, tag) if d.evaluated_condition}
    out["build_type"] = {pkg.get_build_type()}
    return out


@pytest.mark.parametrize("where", ["package.xml", "dgvmsg/package.xml"])
def test_each_generation_gets_its_own_build_and_dependencies(where: str) -> None:
    path = os.path.join(ROOT, where)
    one, two, unset = deps(path, "1"), deps(path, "2"), deps(path, "")
    assert one == unset                     # Debian's ROS 1 may not set ROS_VERSION
    assert one["build_type"] == {"catkin"} and two["build_type"] == {"ament_cmake"}
    assert "catkin" in one["buildtool_depends"] and "catkin" not in two["buildtool_depends"]
    assert "ament_cmake" in two["buildtool_depends"]
    if where == "package.xml":
        assert {"rospy", "diagnostic_updater"} <= one["exec_depends"]
        assert "rclpy" in two["exec_depends"] and "rospy" not in two["exec_depends"]
        assert {"dgvmsg", "tf2_msgs", "python3-serial"} <= one["exec_depends"] & two["exec_depends"]


@pytest.mark.parametrize("name", sorted(ROS2_FIELDS))
def test_ros2_messages_are_the_vendors_in_lower_case(name: str) -> None:
    ros2 = msg_fields(os.path.join(ROOT, "dgvmsg", "ros2", "msg", name + ".msg"))
    assert ros2 == ROS2_FIELDS[name]
    ros1 = msg_fields(os.path.join(ROOT, "dgvmsg", "msg", name + ".msg"))
    assert [n.lower().replace("drivstatus", "driv_status") for _, n in ros1] == \
        [n for _, n in ros2]


def test_bridge_rules_pair_every_message_and_every_field() -> None:
    root = ET.parse(os.path.join(ROOT, "dgvmsg", "package.xml")).getroot()
    exported = root.find("export/ros1_bridge").get("mapping_rules")
    with open(os.path.join(ROOT, "dgvmsg", exported), encoding="utf-8") as f:
        rules = yaml.safe_load(f)
    assert sorted(r["ros1_message_name"] for r in rules) == sorted(ROS2_FIELDS)
    for r in rules:
        assert r["ros1_package_name"] == r["ros2_package_name"] == "dgvmsg"
        assert r["ros1_message_name"] == r["ros2_message_name"]
        name = r["ros1_message_name"]
        ros1 = [n for _, n in msg_fields(os.path.join(ROOT, "dgvmsg", "msg", name + ".msg"))]
        ros2 = [n for _, n in ROS2_FIELDS[name]]
        assert sorted(r["fields_1_to_2"]) == sorted(ros1), name
        assert sorted(r["fields_1_to_2"].values()) == sorted(ros2), name
    cmake = open(os.path.join(ROOT, "dgvmsg", "CMakeLists.txt"), encoding="utf-8").read()
    assert "install(FILES {} DESTINATION share/${{PROJECT_NAME}})".format(exported) in cmake


def ros2_params() -> dict:
    with open(os.path.join(ROOT, "config", "mctrl.ros2.yaml"), encoding="utf-8") as f:
        return yaml.safe_load(f)["/**"]["ros__parameters"]


def test_ros2_parameter_file_lists_every_parameter_with_its_default() -> None:
    want = {k: list(v) if isinstance(v, tuple) else v for k, v in settings.defaults().items()}
    want["diagnostic_period"] = 1.0          # ROS 2 declares it; ROS 1's diagnostic_updater
    assert ros2_params() == want
    text = open(os.path.join(ROOT, "config", "mctrl.ros2.yaml"), encoding="utf-8").read()
    lines = text.splitlines()
    for i, line in enumerate(lines):         # every parameter has its comment line
        if line.startswith("    ") and not line.strip().startswith("#"):
            assert lines[i - 1].strip().startswith("# "), line


def launch(name: str) -> ET.Element:
    return ET.parse(os.path.join(ROOT, "launch", name)).getroot()


def substitute(text: str, args: Dict[str, str]) -> str:
    """$(var X) and $(find-pkg-share/-prefix MCtrlNode) as ros2 launch resolves them,
    with the clone standing for the install space."""
    for ref in re.findall(r"\$\(var (\w+)\)", text):
        assert ref in args, "$(var {}) is not an arg".format(ref)
        text = text.replace("$(var {})".format(ref), args[ref])
    text = text.replace("$(find-pkg-share MCtrlNode)", ROOT)
    text = text.replace("$(find-pkg-prefix MCtrlNode)/lib/MCtrlNode", os.path.join(ROOT, "scripts"))
    assert "$(" not in text, text
    return text


@pytest.mark.parametrize("name", ["mctrl.launch.xml", "sim.launch.xml"])
def test_ros2_launch_files_name_what_exists(name: str) -> None:
    """No launch package installs here: what the files name must exist."""
    from mctrl_node.sim import mctrl_sim
    root = launch(name)
    args = {a.get("name"): a.get("default") for a in root.iter("arg")}
    nodes = list(root.iter("node"))
    assert nodes
    for node in nodes:
        assert node.get("pkg") == "MCtrlNode" and node.get("exec") in INSTALLED
        if node.get("args"):
            settings.positional(["MCtrlNode"] + shlex.split(substitute(node.get("args"), args)))
        for p in node.iter("param"):
            if p.get("from"):
                assert os.path.isfile(substitute(p.get("from"), args)), p.get("from")
            else:
                assert p.get("name") in settings.PARAM_NAMES, p.get("name")
                settings.make_settings({p.get("name"): substitute(p.get("value"), args)}, {})
    for ex in root.iter("executable"):
        cmd = shlex.split(substitute(ex.get("cmd"), args))
        assert os.path.basename(cmd[0]) in INSTALLED and os.path.isfile(cmd[0])
        mctrl_sim.build_parser().parse_args(cmd[1:])
    cmake = open(os.path.join(ROOT, "cmake", "ros2.cmake"), encoding="utf-8").read()
    assert "install(DIRECTORY config docs launch rviz udev urdf DESTINATION share/${PROJECT_NAME})" in cmake
    assert all(x in cmake for x in ("scripts/${PROJECT_NAME}", "scripts/mctrl-sim",
                                    "scripts/mctrl-tool", "scripts/mctrl-tour"))


def test_ros2_parameter_table_lists_every_parameter_and_says_which_are_live() -> None:
    text = open(os.path.join(ROOT, "docs", "ros2.md"), encoding="utf-8").read()
    for name in settings.PARAM_NAMES + ("diagnostic_period",):
        row = re.search(r"^\| `{}` \|.*\| (live|restart) \|".format(name), text, re.M)
        assert row, name
        assert (row.group(1) == "live") == (name in settings.LIVE), name
