"""The one reader of command lines and parameter files (rcl's rules, ROS-free)."""
from __future__ import annotations

import pytest

from mctrl_node.common import parameters as p
from mctrl_node.core.settings import UsageError

ROBOTS = """\
/**:
  ros__parameters:
    port: /dev/ttyUSB0
    baud: 115200
/robot3/MCtrlNode:
  ros__parameters:
    port: /dev/ttyUSB1
"""
WILD = """\
/**/MCtrlNode:
  ros__parameters:
    rate: 20.0
/robot3/*:
  ros__parameters:
    cmd_timeout: 0.25
"*":
  ros__parameters:
    max_rpm: 10
robot3:
  MCtrlNode:
    ros__parameters:
      qos_overrides:
        /robot3/odom:
          publisher:
            depth: 5
"""


def args(*ros: str) -> p.RosArguments:
    return p.RosArguments(list(ros))


@pytest.fixture
def robots(tmp_path) -> str:
    f = tmp_path / "robots.yaml"
    f.write_text(ROBOTS)
    return str(f)


def test_the_full_name_comes_from_the_first_applying_remaps() -> None:
    assert args().fully_qualified_name == "/MCtrlNode"
    assert args("-r", "__ns:=/robot3").fully_qualified_name == "/robot3/MCtrlNode"
    a = args("-r", "__node:=left", "-r", "__node:=right", "--remap", "__ns:=/a/b")
    assert a.fully_qualified_name == "/a/b/left"             # rcl: the first rule wins
    assert args("-r", "__name:=z").name == "z"
    assert args("-r", "other:__node:=x", "-r", "MCtrlNode:__ns:=/q").fully_qualified_name \
        == "/q/MCtrlNode"                                    # a prefix names the node
    with pytest.raises(UsageError, match="absolute"):
        args("-r", "__ns:=robot5")


def test_a_dict_of_launch_ros_keyed_by_the_full_name_reaches_the_node(robots) -> None:
    # Node(namespace='robot3', name='MCtrlNode', parameters=[{'port': ...}])
    a = args("-r", "__node:=MCtrlNode", "-r", "__ns:=/robot3", "--params-file", robots)
    assert a.parameters() == {"port": "/dev/ttyUSB1", "baud": 115200}
    assert args("--params-file", robots).parameters()["port"] == "/dev/ttyUSB0"


def test_sections_count_in_the_order_their_names_first_appear(robots) -> None:
    # -p writes section /**, which the file placed before /robot3/MCtrlNode
    a = args("-r", "__ns:=/robot3", "--params-file", robots, "-p", "port:=/dev/X")
    assert a.parameters()["port"] == "/dev/ttyUSB1"
    b = args("--params-file", robots, "-p", "port:=/dev/X\n...\n")   # launch_ros's yaml.dump
    assert b.parameters()["port"] == "/dev/X"
    c = args("-p", "port:=/dev/X", "--params-file", robots)           # the file overwrites
    assert c.parameters()["port"] == "/dev/ttyUSB0"


def test_wildcards_and_nested_names(tmp_path) -> None:
    f = tmp_path / "wild.yaml"
    f.write_text(WILD)
    here = args("-r", "__ns:=/robot3", "--params-file", str(f)).parameters()
    assert here == {"rate": 20.0, "cmd_timeout": 0.25,
                    "qos_overrides./robot3/odom.publisher.depth": 5}
    assert args("--params-file", str(f)).parameters() == {"rate": 20.0, "max_rpm": 10}
    deep = args("-r", "__ns:=/a/b", "--params-file", str(f)).parameters()
    assert deep == {"rate": 20.0}


def test_a_node_prefixed_rule_is_for_that_node_only() -> None:
    assert args("-p", "MCtrlNode:port:=/dev/A").parameters() == {"port": "/dev/A"}
    assert args("-p", "other:port:=/dev/A").parameters() == {}
    # rclpy matches the prefix as a node at the root: not a namespaced MCtrlNode
    assert args("-r", "__ns:=/r", "-p", "MCtrlNode:port:=/dev/A").parameters() == {}


@pytest.mark.parametrize("ros", [["-p", "port"], ["-p", ":=x"], ["-p", "/x:port:=1"],
                                 ["--params-file"]])
def test_malformed_arguments_are_one_line(ros) -> None:
    with pytest.raises(UsageError):
        p.RosArguments(ros).parameters()


def test_files_rcl_refuses_are_refused(tmp_path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("/robot*/MCtrlNode:\n  ros__parameters:\n    baud: 1\n")
    with pytest.raises(UsageError, match="no node name"):
        args("--params-file", str(bad)).parameters()
    with pytest.raises(UsageError, match="cannot read"):
        args("--params-file", str(tmp_path / "missing.yaml")).parameters()


def test_split_and_other_flags_skip_their_values() -> None:
    user, ros = p.split(["MCtrlNode", "/dev/ttyS1", "--ros-args", "--log-level", "debug",
                         "-p", "baud:=9600", "--", "1", "--ros-args", "-e", "/x"])
    assert user == ["/dev/ttyS1", "1"]
    assert p.RosArguments(ros).parameters() == {"baud": 9600}


def test_either_generations_file_for_a_tool(tmp_path, robots) -> None:
    ros1 = tmp_path / "mctrl.yaml"
    ros1.write_text("port: /dev/ttyS3\nbaud: 9600\n")
    assert p.file_parameters(str(ros1)) == {"port": "/dev/ttyS3", "baud": 9600}
    assert p.file_parameters(robots)["port"] == "/dev/ttyUSB0"
    assert p.file_parameters(robots, "/robot3/MCtrlNode")["port"] == "/dev/ttyUSB1"


def test_ros1_private_words() -> None:
    assert p.private_words(["_port:=/dev/x", "__name:=n", "a:=b", "_rate:=20"]) == \
        {"port": "/dev/x", "rate": 20}
