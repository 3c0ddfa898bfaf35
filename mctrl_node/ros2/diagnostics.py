"""/diagnostics on ROS 2: the statuses of ``common.status`` as one DiagnosticArray,
published on the schedule of ``common.schedule``."""
from __future__ import annotations

from typing import Callable, Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from ..common import topics
from ..common.status import DiagnosticTypes, Tasks, diagnostic_array
from . import qos

TYPES = DiagnosticTypes(DiagnosticArray, DiagnosticStatus, KeyValue,
                        level=lambda level: bytes([level]))


class Diagnostics:
    """``publish()`` puts the tasks on /diagnostics, then runs ``tick`` (called on the
    schedule's thread: the node's slow checks ride on its wakeup, not one of their own)."""

    def __init__(self, node: Node, tasks: Tasks, now: Callable[[], object],
                 tick: Optional[Callable[[], None]] = None) -> None:
        self.tasks = tasks
        self._tick = tick
        self._name = node.get_name()
        self._now = now
        self.publisher = node.create_publisher(
            DiagnosticArray, topics.DIAGNOSTICS, qos.own(qos.STATE),
            event_callbacks=qos.NO_EVENTS, qos_overriding_options=qos.overridable())

    def publish(self) -> None:
        self.publisher.publish(diagnostic_array(self.tasks, TYPES, self._name, self._now()))
        if self._tick is not None:
            self._tick()
