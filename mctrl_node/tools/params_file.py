"""The node's parameters from a parameter file, as the node would read them.

A ROS 1 file (config/mctrl.yaml: the private parameters at the top) or a ROS 2 one
(config/mctrl.ros2.yaml: node sections over ``ros__parameters``, matched to the node's
fully qualified name by rcl's rules: ``common.parameters``), and ``NAME:=VALUE`` words
read as ``rosparam`` and ``_NAME:=VALUE`` read their values.
"""
from __future__ import annotations

from typing import Any, Dict, List

from ..common.parameters import NODE_NAME, file_parameters, yaml_value
from ..core.settings import UsageError, unknown

DEFAULT_NODE = "/" + NODE_NAME


class ParamsError(Exception):
    """A parameter file or override that cannot be used: one line for the user."""


def read_params(path: str, node: str = DEFAULT_NODE) -> Dict[str, Any]:
    """Node ``node``'s parameters in ``path``; unknown names are an error (a typo)."""
    fqn = node if node.startswith("/") else "/" + node
    try:
        params = file_parameters(path, fqn)
    except UsageError as err:
        raise ParamsError(str(err)) from err
    bad = unknown(params)
    if bad:
        raise ParamsError("{}: unknown parameter {} (a typo?)".format(path, ", ".join(bad)))
    return params


def overrides(words: List[str]) -> Dict[str, Any]:
    """``NAME:=VALUE`` (or ``_NAME:=VALUE``) words as parameters, values read as YAML."""
    out: Dict[str, Any] = {}
    for word in words:
        name, sep, value = word.partition(":=")
        if not sep or not name:
            raise ParamsError("expected NAME:=VALUE, got {!r}".format(word))
        name = name.lstrip("_~")
        if unknown({name: None}):
            raise ParamsError("unknown parameter {!r} (a typo?)".format(name))
        out[name] = yaml_value(value)
    return out
