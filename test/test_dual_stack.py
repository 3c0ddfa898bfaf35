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
from mctrl_node.common import parameters
from mctrl_node.core import settings

#: The ROS 2 definitions (rosidl takes lower-case field names only).
ROS2_FIELDS = {
    "DriverNode": [("string", "name"), ("int32", "add"), ("int32", "vrpm"), ("float64", "vspeed")],
    "DriverVelocity": [("DriverNode[]", "driver")],
    "Encounter": [("std_msgs/Header", "header"), ("int32", "devadd"),
                  ("builtin_interfaces/Time", "now"), ("uint32", "encounter"),
                  ("uint16", "driv_status")],
    "EncounterV": [("Encounter[]", "cnt")],
    "MotionState": [("std_msgs/Header", "header"), ("bool", "can_move"), ("string[]", "reasons"),
                    ("string", "detail")],
}
INSTALLED = ("MCtrlNode", "mctrl-sim", "mctrl-tool", "mctrl-tour")
#: Other packages' nodes the ROS 2 launch files start, and the key that installs each
#: (None: only view.launch.xml needs it, and a robot needs no RViz).
FOREIGN = {("robot_state_publisher", "robot_state_publisher"): "robot_state_publisher",
           ("rviz2", "rviz2"): None}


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
        assert "rospy" in one["exec_depends"] and "diagnostic_updater" not in one["exec_depends"]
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


COMMAND = re.compile(r"^\$\(command '(.*)'\)$")


def run_command(value: str, args: Dict[str, str]) -> str:
    """A ``$(command '...')`` value as launch runs it, with the clone's scripts."""
    import subprocess
    import sys
    inner = COMMAND.match(value)
    assert inner, value
    cmd = shlex.split(substitute(inner.group(1), args))
    assert os.path.isfile(cmd[0]), cmd[0]
    out = subprocess.run([sys.executable] + cmd, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return out.stdout


def check_node(node: ET.Element, args: Dict[str, str]) -> Dict[str, str]:
    """What a <node> names exists; returns its parameters as given."""
    given = {}
    for p in node.iter("param"):
        if p.get("from"):
            assert os.path.isfile(substitute(p.get("from"), args)), p.get("from")
        else:
            given[p.get("name")] = p.get("value")
    if node.get("pkg") == "MCtrlNode":
        assert node.get("exec") in INSTALLED
        if node.get("args"):
            settings.positional(["MCtrlNode"] + shlex.split(substitute(node.get("args"), args)))
        for name, value in given.items():
            if name in parameters.RCLPY_OWN:
                settings.flag(substitute(value, args), name)
                continue
            assert name in settings.PARAM_NAMES, name
            settings.make_settings({name: substitute(value, args)}, {})
        return given
    assert (node.get("pkg"), node.get("exec")) in FOREIGN, node.attrib
    if node.get("exec") == "rviz2":
        flag, config = shlex.split(substitute(node.get("args"), args))
        assert flag == "-d" and os.path.isfile(config), config
    return given


@pytest.mark.parametrize("name", ["mctrl.launch.xml", "sim.launch.xml", "view.launch.xml"])
def test_ros2_launch_files_name_what_exists(name: str) -> None:
    """No launch package installs here: what the files name must exist."""
    from mctrl_node.sim import mctrl_sim
    root = launch(name)
    args = {a.get("name"): a.get("default") for a in root.findall("arg")}
    nodes = list(root.iter("node"))
    assert nodes
    for node in nodes:
        if node.get("if"):
            assert substitute(node.get("if"), args) in ("true", "false")
        check_node(node, args)
    for ex in root.iter("executable"):
        cmd = shlex.split(substitute(ex.get("cmd"), args))
        assert os.path.basename(cmd[0]) in INSTALLED and os.path.isfile(cmd[0])
        mctrl_sim.build_parser().parse_args(cmd[1:])
    for inc in root.iter("include"):
        included = launch(os.path.basename(substitute(inc.get("file"), args)))
        declared = {a.get("name") for a in included.iter("arg") if a.get("name")}
        assert {a.get("name") for a in inc.iter("arg")} <= declared
    cmake = open(os.path.join(ROOT, "cmake", "ros2.cmake"), encoding="utf-8").read()
    assert ("install(DIRECTORY config docs launch rviz udev urdf DESTINATION "
            "share/${PROJECT_NAME})") in cmake
    assert all(x in cmake for x in ("scripts/${PROJECT_NAME}", "scripts/mctrl-sim",
                                    "scripts/mctrl-tool", "scripts/mctrl-tour"))


@pytest.mark.parametrize("name, extra", [("mctrl.launch.xml", {}), ("sim.launch.xml", {}),
                                         ("mctrl.launch.xml", {"frame_prefix": "robot1/"})])
def test_ros2_launch_gives_robot_state_publisher_the_nodes_model(name: str, extra) -> None:
    """robot_description as a string (type="str": launch would read the XML as YAML
    otherwise), made from the node's own file and frames."""
    root = launch(name)
    args = {a.get("name"): a.get("default") for a in root.findall("arg")}
    args.update(extra)
    nodes = {n.get("exec"): n for n in root.iter("node")}
    rsp = nodes["robot_state_publisher"]
    assert rsp.get("if") == "$(var robot_state_publisher)"
    assert args["robot_state_publisher"] == "true"
    assert rsp.get("namespace") == nodes["MCtrlNode"].get("namespace")
    param = next(p for p in rsp.iter("param") if p.get("name") == "robot_description")
    assert param.get("type") == "str"
    robot = ET.fromstring(run_command(param.get("value"), args))
    mine = check_node(nodes["MCtrlNode"], args)
    base = substitute(mine.get("base_frame", settings.Settings().base_frame), args)
    assert robot.find("link").get("name") == base
    assert {"{}front_left_wheel".format(extra.get("frame_prefix", ""))} <= {
        k.get("name") for k in robot.iter("link")}


#: Every shipped launch file that starts the node: the ROS 1 ones and their ROS 2 twins.
NODE_LAUNCH_FILES = ("Controller-test.launch", "mctrl.launch", "sim.launch", "mctrl.launch.xml",
                     "sim.launch.xml", "control.launch.xml")


@pytest.mark.parametrize("name", NODE_LAUNCH_FILES)
def test_every_launch_file_respawns_the_node_after_a_short_delay(name: str) -> None:
    """A node that exits for a fault of its own comes back (docs/safety.md): respawn as
    roslaunch and launch_ros read it (a boolean, a delay in seconds), never required,
    which would end the whole launch instead (roslaunch refuses the two together)."""
    key = "type" if name.endswith(".launch") else "exec"
    nodes = [n for n in launch(name).iter("node")
             if n.get("pkg") == "MCtrlNode" and n.get(key) == "MCtrlNode"]
    assert len(nodes) == 1, name
    node = nodes[0]
    assert node.get("respawn") == "true" and node.get("required") is None, node.attrib
    assert 0.5 <= float(node.get("respawn_delay", "0")) <= 5.0, node.attrib


def test_ros2_rviz_config_shows_the_model_tf_and_odometry() -> None:
    with open(os.path.join(ROOT, "rviz", "mctrl.ros2.rviz"), encoding="utf-8") as f:
        config = yaml.safe_load(f)["Visualization Manager"]
    displays = {d["Class"]: d for d in config["Displays"]}
    assert set(displays) == {"rviz_default_plugins/" + k for k in
                             ("Grid", "RobotModel", "TF", "Odometry")}
    assert displays["rviz_default_plugins/RobotModel"]["Description Topic"] == {
        "Depth": 5, "Durability Policy": "Transient Local", "History Policy": "Keep Last",
        "Reliability Policy": "Reliable", "Value": "/robot_description"}
    assert displays["rviz_default_plugins/Odometry"]["Topic"]["Value"] == "/" + "odom"
    assert config["Global Options"]["Fixed Frame"] == settings.Settings().odom_frame
    with open(os.path.join(ROOT, "rviz", "mctrl.rviz"), encoding="utf-8") as f:
        ros1 = yaml.safe_load(f)["Visualization Manager"]
    assert ros1["Views"]["Current"]["Focal Point"] == config["Views"]["Current"]["Focal Point"]


def test_ros2_parameter_table_lists_every_parameter_and_says_which_are_live() -> None:
    text = open(os.path.join(ROOT, "docs", "ros2.md"), encoding="utf-8").read()
    for name in settings.PARAM_NAMES + tuple(p[0] for p in parameters.ros2_only()):
        row = re.search(r"^\| `{}` \|.*\| (live|restart) \|".format(name), text, re.M)
        assert row, name
        assert (row.group(1) == "live") == (name in settings.LIVE), name
