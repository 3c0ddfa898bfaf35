"""A publisher of the other message type on a command topic: one clear line, not silence.

DDS does not match a Twist publisher with a TwistStamped subscription (or the other way
round), and Fast DDS raises no incompatible-type event here, so the robot would stand
still with no word said. The graph is asked on the diagnostics thread's wakeup.

Discovery can show a publisher's endpoint before its node's name (rmw then says
``_NODE_NAME_UNKNOWN_``); such a publisher is named a few checks later, when the name
has come, or as unnamed if it never does (a DDS participant that is not a ROS node).
"""
from __future__ import annotations

from typing import Any, Dict, List, Set, Tuple

UNKNOWN_NAME = "_NODE_NAME_UNKNOWN_"
"""What rmw_dds_common reports for a node whose name discovery has not brought yet."""
UNKNOWN_GRACE = 3
"""Checks an unnamed publisher waits for its name before it is said as unnamed."""


def type_name(cls: type) -> str:
    """``geometry_msgs/msg/Twist`` for a generated message class."""
    module = cls.__module__.split(".")
    return "{}/msg/{}".format(module[0], cls.__name__)


class CommandTypeWatch:
    """Warns once per publisher of ``topic`` whose type is not the subscription's."""

    def __init__(self, node: Any, topic: str, expected: type, fix: str) -> None:
        self._node = node
        self._topic = node.resolve_topic_name(topic)
        self._expected = type_name(expected)
        self._fix = fix
        self._said: Set[Tuple[str, str, str]] = set()
        self._unnamed: Dict[str, int] = {}

    def check(self) -> List[str]:
        out = []
        for info in self._node.get_publishers_info_by_topic(self._topic):
            key = (info.node_namespace, info.node_name, info.topic_type)
            if info.topic_type == self._expected or key in self._said:
                continue
            if info.node_name == UNKNOWN_NAME and not self._waited(info.topic_type):
                continue
            self._said.add(key)
            who = self._who(info)
            out.append("{}: the publisher {} sends {}, this node takes {}: nothing it sends is "
                       "obeyed. {} (or publish {})".format(
                           self._topic, who, info.topic_type, self._expected, self._fix,
                           self._expected))
        return out

    def _waited(self, topic_type: str) -> bool:
        """Whether an unnamed publisher of ``topic_type`` has waited its grace out."""
        seen = self._unnamed.get(topic_type, 0) + 1
        self._unnamed[topic_type] = seen
        return seen > UNKNOWN_GRACE

    @staticmethod
    def _who(info: Any) -> str:
        if info.node_name == UNKNOWN_NAME:
            return "(a DDS participant with no ROS node name)"
        return "{}/{}".format(info.node_namespace.rstrip("/"), info.node_name)
