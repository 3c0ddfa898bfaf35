"""The node's parameters from a parameter file, as the node would read them.

A ROS 1 file (config/mctrl.yaml: the private parameters at the top) or a ROS 2 one
(config/mctrl.ros2.yaml: ``/**`` or ``MCtrlNode`` over ``ros__parameters``), and
``NAME:=VALUE`` words read as ``rosparam`` and ``_NAME:=VALUE`` read their values.
"""
from __future__ import annotations

from typing import Any, Dict, List

from ..core.settings import unknown

ROS2_KEY = "ros__parameters"
#: The node sections of a ROS 2 file that are the node's, the wildcard first.
ROS2_NODES = ("/**", "MCtrlNode", "/MCtrlNode")


class ParamsError(Exception):
    """A parameter file or override that cannot be used: one line for the user."""


def read_params(path: str) -> Dict[str, Any]:
    """The node's parameters in ``path``; unknown names are an error (a typo)."""
    import yaml
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except OSError as err:
        raise ParamsError("cannot read {}: {}".format(path, err.strerror or err)) from None
    except yaml.YAMLError as err:
        raise ParamsError("{} is not YAML: {}".format(path, str(err).splitlines()[0])) from None
    if not isinstance(data, dict):
        raise ParamsError("{} holds no parameters".format(path))
    params = _ros2_section(data) if _is_ros2(data) else dict(data)
    bad = unknown(params)
    if bad:
        raise ParamsError("{}: unknown parameter {} (a typo?)".format(path, ", ".join(bad)))
    return params


def _is_ros2(data: Dict[str, Any]) -> bool:
    return any(isinstance(v, dict) and ROS2_KEY in v for v in data.values())


def _ros2_section(data: Dict[str, Any]) -> Dict[str, Any]:
    params: Dict[str, Any] = {}
    for node in ROS2_NODES:
        section = data.get(node)
        if isinstance(section, dict):
            params.update(section.get(ROS2_KEY) or {})
    return params


def overrides(words: List[str]) -> Dict[str, Any]:
    """``NAME:=VALUE`` (or ``_NAME:=VALUE``) words as parameters, values read as YAML."""
    import yaml
    out: Dict[str, Any] = {}
    for word in words:
        name, sep, value = word.partition(":=")
        if not sep or not name:
            raise ParamsError("expected NAME:=VALUE, got {!r}".format(word))
        name = name.lstrip("_~")
        if unknown({name: None}):
            raise ParamsError("unknown parameter {!r} (a typo?)".format(name))
        try:
            out[name] = yaml.safe_load(value) if value else ""
        except yaml.YAMLError:
            out[name] = value
    return out
