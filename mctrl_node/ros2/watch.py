"""A publisher of the other message type on a command topic: one clear line, not silence.

DDS does not match a Twist publisher with a TwistStamped subscription (or the other way
round), and Fast DDS raises no incompatible-type event here, so the robot would stand
still with no word said. The graph is asked on the diagnostics thread's wakeup.
"""
from __future__ import annotations

from typing import Any, List, Set, Tuple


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

    def check(self) -> List[str]:
        out = []
        for info in self._node.get_publishers_info_by_topic(self._topic):
            key = (info.node_namespace, info.node_name, info.topic_type)
            if info.topic_type == self._expected or key in self._said:
                continue
            self._said.add(key)
            who = "{}/{}".format(info.node_namespace.rstrip("/"), info.node_name)
            out.append("{}: the publisher {} sends {}, this node takes {}: nothing it sends is "
                       "obeyed. {} (or publish {})".format(
                           self._topic, who, info.topic_type, self._expected, self._fix,
                           self._expected))
        return out
