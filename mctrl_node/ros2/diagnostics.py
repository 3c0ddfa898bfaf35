"""/diagnostics on ROS 2: the statuses of ``common.status`` as a DiagnosticArray, called
on the schedule of ``common.schedule`` (diagnostic_updater has no wheel here, and its
ROS 1 form names each status ``node: status`` with a hardware id, as this does)."""
from __future__ import annotations

from typing import Callable, Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from ..common.status import Status, Tasks
from . import qos


def to_message(st: Status, node_name: str, hardware_id: str) -> DiagnosticStatus:
    return DiagnosticStatus(level=bytes([st.level]), name="{}: {}".format(node_name, st.name),
                            message=st.message, hardware_id=hardware_id,
                            values=[KeyValue(key=k, value=v) for k, v in st.values])


class Diagnostics:
    """``publish()`` puts the tasks on /diagnostics, then runs ``tick`` (called on the
    schedule's thread: the node's slow checks ride on its wakeup, not one of their own)."""

    def __init__(self, node: Node, tasks: Tasks, now: Callable[[], object],
                 tick: Optional[Callable[[], None]] = None) -> None:
        self.tasks = tasks
        self._tick = tick
        self._name = node.get_name()
        self._hardware_id = "F407 motion controller on {}".format(tasks.s.port)
        self._now = now
        self._pub = node.create_publisher(DiagnosticArray, "/diagnostics", qos.own(qos.STATE),
                                          event_callbacks=qos.NO_EVENTS,
                                          qos_overriding_options=qos.overridable())

    def publish(self) -> None:
        msg = DiagnosticArray(status=[to_message(st, self._name, self._hardware_id)
                                      for st in self.tasks.all()])
        msg.header.stamp = self._now()
        self._pub.publish(msg)
        if self._tick is not None:
            self._tick()
