"""The node's parameters read from command lines and parameter files, as ROS reads them.

One reader for the ROS 2 node's early start (the port is claimed before the node
exists), for ``mctrl-tool urdf --config`` and for every tool that reads a parameter
file. No ROS here: the rules are rcl's and rclpy's, written down from their sources:

- ``--ros-args ... [--]`` sections (several may come); ``-r``/``--remap``,
  ``-p``/``--param``, ``--params-file``, ``-e``, ``--log-*`` take a value.
- The node's name and namespace: the *first* ``-r [NODE:]__node:=`` (or ``__name``) and
  ``-r [NODE:]__ns:=`` rule that applies (rcl_remap_first_match), NODE being the name the
  code gives (MCtrlNode).
- Every ``--params-file`` and ``-p`` goes, in command-line order, into one table of node
  sections keyed by the name as written (``/**``, ``MCtrlNode``, ``/robot3/*``, ...);
  ``-p NAME:=VALUE`` writes section ``/**``, ``-p NODE:NAME:=VALUE`` section ``NODE``
  (rcl_yaml_param_parser's find_node). A section is placed where its name first
  appears; a later value of the same section and name overwrites.
- The node takes the sections whose name, with a ``/`` put in front, matches its fully
  qualified name as a regular expression in which ``/*`` stands for ``(/\\w+)`` (so
  ``/**`` is ``(/\\w+)*``), in the table's order, later ones winning (rclpy
  ``_populate_node_parameters_from_rcl_params``).

ROS 1 files are rosparam's: the node's private parameters at the top of the file.
"""
from __future__ import annotations

import os
import re
from typing import Any, Dict, Iterator, List, NamedTuple, Optional, Sequence, Tuple

import yaml

from ..core.settings import NODE_NAME, UsageError

ROS_ARGS = "--ros-args"
#: Between a parameter's (or a remap's) name and its value on every command line.
ASSIGN = ":="
END_OF_ROS_ARGS = "--"
PARAMS_KEY = "ros__parameters"
ANY_NODE = "/**"
REMAP_FLAGS = ("-r", "--remap")
PARAM_FLAGS = ("-p", "--param")
PARAMS_FILE_FLAG = "--params-file"
#: The other ROS arguments that take a value (rcl/arguments.h).
VALUED_FLAGS = ("-e", "--enclave", "--log-level", "--log-file-name", "--log-config-file")
NODE_REMAPS = ("__node", "__name")
NS_REMAP = "__ns"
TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
#: What rclpy declares on every node by itself.
RCLPY_OWN = ("use_sim_time", "start_type_description_service")
STAMPED_CMD_VEL = "enable_stamped_cmd_vel"
#: The ROS 2 node as a lifecycle node (docs/ros2.md "Managed node"), read at start.
MANAGED = "managed"
#: The distributions whose nav2 publishes a plain Twist by default; later ones stamp it.
UNSTAMPED_DISTROS = ("foxy", "galactic", "humble", "iron", "jazzy")
#: rclpy's major version from Kilted on (Jazzy's is 7), for a set-up without ROS_DISTRO.
STAMPED_RCLPY = 8


def stamped_by_default(distro: str = "") -> bool:
    """nav2's ``enable_stamped_cmd_vel`` default on the running distribution: false up to
    Jazzy, true from Kilted on (ROS_DISTRO, else rclpy's version)."""
    distro = (distro or os.environ.get("ROS_DISTRO", "")).strip().lower()
    if distro:
        return distro not in UNSTAMPED_DISTROS
    from importlib import metadata
    try:
        return int(metadata.version("rclpy").split(".")[0]) >= STAMPED_RCLPY
    except (metadata.PackageNotFoundError, ValueError):
        return False


def ros2_only() -> List[Tuple[str, Any, str, str]]:
    """The parameters only the ROS 2 node declares, as ``settings.describe()`` lists
    the table's: (name, default, unit, doc)."""
    return [(STAMPED_CMD_VEL, stamped_by_default(), "",
             "cmd_vel is geometry_msgs/TwistStamped (nav2's default from Kilted on)"),
            (MANAGED, False, "", "a lifecycle node: the port opens on configure, commands "
             "are obeyed only while active")]


def split(argv: Sequence[str]) -> Tuple[List[str], List[str]]:
    """(the user's arguments, the ROS arguments) of ``argv[1:]``; ``--`` ends a
    ``--ros-args`` section, and there may be several."""
    user: List[str] = []
    ros: List[str] = []
    inside = False
    for a in argv[1:]:
        if a == ROS_ARGS:
            inside = True
        elif inside and a == END_OF_ROS_ARGS:
            inside = False
        elif inside:
            ros.append(a)
        else:
            user.append(a)
    return user, ros


def yaml_value(text: str) -> Any:
    """A ``-p`` or ``NAME:=VALUE`` value as rcl reads it: YAML (``10`` an integer,
    ``10.0`` a double, ``[1, 2]`` an array), else the text itself."""
    try:
        return yaml.safe_load(text) if text else ""
    except yaml.YAMLError:
        return text


class Source(NamedTuple):
    """One ``--params-file FILE`` (``is_file``) or ``-p RULE`` of a command line."""

    is_file: bool
    text: str


class RosArguments:
    """What the ROS arguments of one process say about its node: name, namespace and
    the parameter sources in order."""

    def __init__(self, ros: Sequence[str], name: str = NODE_NAME) -> None:
        self.given_name = name
        self.remaps: List[str] = []
        self.sources: List[Source] = []
        words = list(ros)
        i = 0
        while i < len(words):
            flag = words[i]
            takes = flag in REMAP_FLAGS + PARAM_FLAGS + VALUED_FLAGS + (PARAMS_FILE_FLAG,)
            if takes and i + 1 >= len(words):
                raise UsageError("{} needs a value after it".format(flag))
            value = words[i + 1] if takes else ""
            if flag in REMAP_FLAGS:
                self.remaps.append(value)
            elif flag in PARAM_FLAGS:
                self.sources.append(Source(False, value))
            elif flag == PARAMS_FILE_FLAG:
                self.sources.append(Source(True, value))
            i += 2 if takes else 1
        if not self.namespace.startswith("/"):
            raise UsageError("-r __ns:= takes an absolute namespace, such as /{}".format(
                self.namespace))

    def _remapped(self, keys: Tuple[str, ...]) -> Optional[str]:
        """The first remap rule of ``keys`` that applies to this node, its value."""
        for rule in self.remaps:
            match, sep, value = rule.partition(ASSIGN)
            if not sep:
                continue
            node, colon, what = match.rpartition(":")
            if what in keys and (not colon or node == self.given_name):
                return value
        return None

    @property
    def name(self) -> str:
        return self._remapped(NODE_REMAPS) or self.given_name

    @property
    def namespace(self) -> str:
        return self._remapped((NS_REMAP,)) or "/"

    @property
    def fully_qualified_name(self) -> str:
        return self.namespace.rstrip("/") + "/" + self.name

    def parameters(self) -> Dict[str, Any]:
        """This node's parameters from every source, as rclpy will give them to it."""
        table = SectionTable()
        for source in self.sources:
            if source.is_file:
                for section, params in file_sections(source.text):
                    table.add(section, params)
            else:
                table.add(*param_rule(source.text))
        return table.for_node(self.fully_qualified_name)


class SectionTable:
    """Node sections in the order their names first appear, each a dict of parameters."""

    def __init__(self) -> None:
        self._sections: Dict[str, Dict[str, Any]] = {}

    def add(self, section: str, params: Dict[str, Any]) -> None:
        self._sections.setdefault(section, {}).update(params)

    def for_node(self, fqn: str) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for section, params in self._sections.items():
            if section_matches(section, fqn):
                out.update(params)
        return out


def section_matches(section: str, fqn: str) -> bool:
    """Whether the node section ``section`` of a parameter file is node ``fqn``'s."""
    name = section if section.startswith("/") else "/" + section
    try:
        return re.fullmatch(name.replace("/*", r"(/\w+)"), fqn, re.ASCII) is not None
    except re.error:
        return False   # rclpy's std::regex would refuse it as well: nobody's section


def valid_section(section: str) -> bool:
    """rcl_yaml_param_parser's check: each part of the name a ROS name token, or a
    whole ``*`` or ``**``."""
    parts = section[1:].split("/") if section.startswith("/") else section.split("/")
    return all(p in ("*", "**") or TOKEN.fullmatch(p) for p in parts)


def assignment(word: str) -> Optional[Tuple[str, str]]:
    """``NAME:=VALUE`` as (NAME, the value's text), None for a word that is not one: the
    one reader of the form for ``-p``, rospy's ``_NAME:=VALUE`` and the tools' words."""
    name, sep, text = word.partition(ASSIGN)
    if not sep or not name or name.startswith("-"):
        return None
    return name, text


def param_rule(rule: str) -> Tuple[str, Dict[str, Any]]:
    """``[NODE:]NAME:=VALUE`` as (section, {NAME: value})."""
    got = assignment(rule)
    if got is None:
        raise UsageError("-p takes NAME:=VALUE, got {!r}".format(rule))
    match, text = got
    node, colon, name = match.rpartition(":")
    if not name or (colon and not TOKEN.fullmatch(node)):
        raise UsageError("-p takes NAME:=VALUE or NODE:NAME:=VALUE (NODE a plain node "
                         "name), got {!r}".format(rule))
    return (node if colon else ANY_NODE), {name: yaml_value(text)}


def load_yaml(path: str) -> Dict[Any, Any]:
    """A parameter file's YAML mapping; UsageError when it cannot be one."""
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f)
    except OSError as err:
        raise UsageError("cannot read {}: {}".format(
            path, err.strerror or err)) from err
    except yaml.YAMLError as err:
        raise UsageError("the parameter file {} is not YAML: {}".format(
            path, str(err).splitlines()[0])) from err
    if not isinstance(data, dict):
        raise UsageError("the parameter file {} holds no node's parameters".format(path))
    return data


def file_sections(path: str) -> List[Tuple[str, Dict[str, Any]]]:
    """The node sections of a ROS 2 parameter file in order: (name as written, the
    parameters with nested names joined by dots)."""
    return list(_sections(load_yaml(path), ""))


def _sections(data: Dict[Any, Any], prefix: str) -> Iterator[Tuple[str, Dict[str, Any]]]:
    for key, value in data.items():
        if str(key) == PARAMS_KEY and prefix and isinstance(value, dict):
            if not valid_section(prefix):
                raise UsageError("node section {!r} of a parameter file is no node name: "
                                 "write names of letters, digits and _, or * and ** for "
                                 "whole ones (rcl refuses the file)".format(prefix))
            yield prefix, dict(_flatten(value, ""))
        elif isinstance(value, dict):
            yield from _sections(value, prefix + "/" + str(key) if prefix else str(key))


def _flatten(params: Dict[Any, Any], prefix: str) -> Iterator[Tuple[str, Any]]:
    for key, value in params.items():
        name = prefix + str(key)
        if isinstance(value, dict):
            yield from _flatten(value, name + ".")
        else:
            yield name, value


def is_ros2_file(data: Dict[Any, Any]) -> bool:
    """A ROS 2 parameter file (node sections over ``ros__parameters``), not rosparam's."""
    return next(_sections(data, ""), None) is not None


def file_parameters(path: str, fqn: str = "/" + NODE_NAME) -> Dict[str, Any]:
    """Node ``fqn``'s parameters in one file of either generation: a ROS 2 file's
    matching sections, or a ROS 1 file's top level (rosparam loads it into ``~``)."""
    data = load_yaml(path)
    if not is_ros2_file(data):
        return {str(k): v for k, v in data.items()}
    table = SectionTable()
    for section, params in _sections(data, ""):
        table.add(section, params)
    return table.for_node(fqn)


def private_words(argv: Sequence[str]) -> Dict[str, Any]:
    """The ``_NAME:=VALUE`` private parameters of a ROS 1 command line, as rospy reads
    them (``__name:=`` and the other special keys are remaps, not parameters)."""
    out: Dict[str, Any] = {}
    for word in argv:
        got = assignment(word)
        if got is not None and got[0].startswith("_") and not got[0].startswith("__"):
            out[got[0][1:]] = yaml_value(got[1])
    return out
