"""The command line of the ROS 2 node, read before rclpy starts: the vendor's positional
arguments, and what ``--ros-args`` sets (``-p NAME:=VALUE``, ``--params-file FILE``).

The port is claimed before the node exists, so its name and baud must be known from the
command line alone; the same reading names the parameters nothing declares (typos).
"""
from __future__ import annotations

from typing import Any, Dict, List, Sequence, Tuple

import yaml

from ..core.settings import UsageError

NODE_NAME = "MCtrlNode"
ROS_ARGS = "--ros-args"


def split(argv: Sequence[str]) -> Tuple[List[str], List[str]]:
    """(the user's arguments, the ROS arguments) of ``argv[1:]``; ``--`` ends a
    ``--ros-args`` section, and there may be several."""
    user: List[str] = []
    ros: List[str] = []
    inside = False
    for a in argv[1:]:
        if a == ROS_ARGS:
            inside = True
        elif inside and a == "--":
            inside = False
        elif inside:
            ros.append(a)
        else:
            user.append(a)
    return user, ros


def _value(text: str) -> Any:
    """A ``-p`` value as rcl reads it: YAML (``10`` int, ``10.0`` double, ``[1, 2]``)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def node_name(ros: Sequence[str]) -> str:
    """The node's name after a ``-r __node:=NAME`` remap, else MCtrlNode."""
    name = NODE_NAME
    for flag, arg in zip(ros, ros[1:]):
        if flag in ("-r", "--remap") and arg.startswith(("__node:=", "__name:=")):
            name = arg.split(":=", 1)[1]
    return name


def overrides(ros: Sequence[str]) -> Dict[str, Any]:
    """The parameters the ROS arguments set for this node, later ones winning, as rcl
    applies them: parameter files in order, then ``-p``."""
    name = node_name(ros)
    out: Dict[str, Any] = {}
    params: Dict[str, Any] = {}
    for flag, arg in zip(ros, ros[1:]):
        if flag == "--params-file":
            out.update(from_file(arg, name))
        elif flag in ("-p", "--param"):
            if ":=" not in arg:
                raise UsageError("-p takes NAME:=VALUE, got {!r}".format(arg))
            key, text = arg.split(":=", 1)
            params[key.split(":", 1)[-1]] = _value(text)   # "node:name" targets a node
    out.update(params)
    return out


def from_file(path: str, name: str) -> Dict[str, Any]:
    """The ``ros__parameters`` a parameter file gives node ``name`` (or ``/**``)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f) or {}
    except OSError as err:
        raise UsageError("cannot read the parameter file {}: {}".format(
            path, err.strerror or err)) from err
    except yaml.YAMLError as err:
        raise UsageError("the parameter file {} is not YAML: {}".format(path, err)) from err
    if not isinstance(data, dict):
        raise UsageError("the parameter file {} holds no node's parameters".format(path))
    out: Dict[str, Any] = {}
    for key in ("/**", "**", name, "/" + name):
        section = data.get(key)
        if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
            out.update(section["ros__parameters"])
    return out
