"""The command-type watch on a stand-in graph: who is named, when, and only once."""
from __future__ import annotations

from types import SimpleNamespace
from typing import List

from geometry_msgs.msg import Twist, TwistStamped

from mctrl_node.ros2.watch import UNKNOWN_GRACE, UNKNOWN_NAME, CommandTypeWatch


class Graph:
    """What `get_publishers_info_by_topic` answers, set by the test."""

    def __init__(self) -> None:
        self.publishers: List[SimpleNamespace] = []

    def resolve_topic_name(self, topic: str) -> str:
        return "/" + topic

    def get_publishers_info_by_topic(self, topic: str) -> List[SimpleNamespace]:
        assert topic == "/cmd_vel"
        return list(self.publishers)


def publisher(name: str, cls: type = TwistStamped) -> SimpleNamespace:
    return SimpleNamespace(node_namespace="/", node_name=name,
                           topic_type="geometry_msgs/msg/" + cls.__name__)


def watch(graph: Graph) -> CommandTypeWatch:
    return CommandTypeWatch(graph, "cmd_vel", Twist, "Set enable_stamped_cmd_vel:=true")


def test_a_named_publisher_of_the_other_type_is_said_once() -> None:
    graph = Graph()
    graph.publishers = [publisher("commander"), publisher("teleop", Twist)]
    w = watch(graph)
    lines = w.check()
    assert len(lines) == 1 and "/commander sends geometry_msgs/msg/TwistStamped" in lines[0]
    assert w.check() == []


def test_a_name_discovery_has_not_brought_yet_is_waited_for() -> None:
    graph = Graph()
    graph.publishers = [publisher(UNKNOWN_NAME)]
    w = watch(graph)
    assert w.check() == []
    graph.publishers = [publisher("commander")]
    lines = w.check()
    assert len(lines) == 1 and "/commander sends" in lines[0]


def test_a_name_that_never_comes_is_said_as_unnamed() -> None:
    graph = Graph()
    graph.publishers = [publisher(UNKNOWN_NAME)]
    w = watch(graph)
    said = [w.check() for _ in range(UNKNOWN_GRACE + 2)]
    assert [len(s) for s in said] == [0] * UNKNOWN_GRACE + [1, 0]
    assert "no ROS node name" in said[UNKNOWN_GRACE][0]
    assert UNKNOWN_NAME not in said[UNKNOWN_GRACE][0]
