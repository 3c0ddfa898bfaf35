"""The early reader (``common.parameters``) against rclpy itself: for the command lines
launch_ros writes on Jazzy and Kilted, the node's full name and its parameters must be
what rclpy gives the node it creates. launch_ros (``actions/node.py``) writes:

- ``Node(name=N)`` -> ``-r __node:=N``; ``namespace=NS`` -> ``-r __ns:=/NS``;
- a dict in ``parameters`` -> ``--params-file /tmp/launch_params_X`` keyed by the full
  name when name and namespace are given, else ``/**``;
- a file in ``parameters``, XML ``<param from>`` and ``SetParametersFromFile`` ->
  ``--params-file FILE``; XML ``<param name value>`` -> ``-p NAME:=yaml.dump(VALUE)``;
  ``SetParameter`` -> ``-p NAME:=VALUE``, before the node's own.
"""
from __future__ import annotations

import array
import os
from typing import Any, Dict, List

import pytest
import yaml

from helpers import ROOT
from mctrl_node.common.parameters import RosArguments, split

CONFIG = os.path.join(ROOT, "config", "mctrl.ros2.yaml")
#: What rclpy declares on every node by itself.
RCLPY_OWN = ("use_sim_time", "start_type_description_service")


def plain(value: Any) -> Any:
    return list(value) if isinstance(value, (array.array, tuple, list)) else value


def launch_dict(tmp_path, fqn: str, params: Dict[str, Any]) -> str:
    """The temporary file of launch_ros's ``_create_params_file_from_dict``."""
    f = tmp_path / "launch_params_{}".format(abs(hash((fqn, tuple(params)))))
    f.write_text(yaml.dump({fqn: {"ros__parameters": params}}, default_flow_style=False))
    return str(f)


def rclpy_sees(argv: List[str]):
    import rclpy
    ctx = rclpy.Context()
    rclpy.init(args=argv, context=ctx)
    try:
        node = rclpy.create_node("MCtrlNode", context=ctx,
                                 automatically_declare_parameters_from_overrides=True)
        try:
            return node.get_fully_qualified_name(), {
                k: plain(v.value) for k, v in node.get_parameters_by_prefix("").items()
                if k not in RCLPY_OWN}
        finally:
            node.destroy_node()
    finally:
        ctx.shutdown()


def command_lines(tmp_path) -> List[List[str]]:
    robot3 = launch_dict(tmp_path, "/robot3/MCtrlNode", {"port": "/dev/ttyUSB1"})
    anyone = launch_dict(tmp_path, "/**", {"port": "/dev/ttyUSB2", "max_rpm": 900})
    wild = tmp_path / "wild.yaml"
    wild.write_text("/**/MCtrlNode:\n  ros__parameters:\n    rate: 20.0\n"
                    "/robot3/*:\n  ros__parameters:\n    cmd_timeout: 0.25\n"
                    "'*':\n  ros__parameters:\n    max_rpm: 10\n"
                    "robot3:\n  MCtrlNode:\n    ros__parameters:\n      qos_overrides:\n"
                    "        /robot3/odom:\n          publisher:\n            depth: 5\n")
    node, ns = ["-r", "__node:=MCtrlNode"], ["-r", "__ns:=/robot3"]
    xml_port = ["-p", "port:=" + yaml.dump("/dev/ttyUSB1")]
    return [
        ["--ros-args"] + node + ["--params-file", CONFIG],                       # <param from>
        ["--ros-args"] + node + ns + ["--params-file", CONFIG] + xml_port,       # + <param value>
        ["--ros-args"] + node + ns + ["--params-file", CONFIG, "--params-file", robot3],
        ["--ros-args"] + node + ["--params-file", CONFIG, "--params-file", robot3],
        ["--ros-args"] + ns + ["--params-file", anyone],                          # no name: /**
        ["--ros-args", "-p", "port:=/dev/ttyUSB3"] + node + ns + ["--params-file", robot3],
        ["--ros-args", "--params-file", CONFIG] + node + ["-p", "baud:=9600"],   # SetParameter*
        ["--ros-args"] + ns + ["--params-file", str(wild)],
        ["--ros-args", "-r", "__ns:=/a/b", "--params-file", str(wild)],
        ["--ros-args", "--params-file", str(wild), "-p", "MCtrlNode:max_rpm:=20"],
        ["--ros-args"] + ns + ["-p", "MCtrlNode:max_rpm:=20"],
        ["--ros-args", "-r", "__node:=left", "-r", "__node:=right", "-p", "left:baud:=1"],
        ["--ros-args", "-r", "__name:=z", "--", "--ros-args", "-r", "__ns:=/q",
         "-p", "port:=/dev/z"],
    ]


@pytest.mark.parametrize("index", range(13))
def test_the_reader_agrees_with_rclpy(tmp_path, index) -> None:
    argv = ["MCtrlNode"] + command_lines(tmp_path)[index]
    fqn, theirs = rclpy_sees(argv)
    ours = RosArguments(split(argv)[1])
    assert ours.fully_qualified_name == fqn
    assert {k: plain(v) for k, v in ours.parameters().items()} == theirs
