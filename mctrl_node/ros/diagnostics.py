"""/diagnostics on ROS 1: the statuses of ``common.status`` as one DiagnosticArray,
published on the schedule of ``common.schedule`` (every ``~diagnostic_period``, and at
once when the serial link's level changes)."""
from __future__ import annotations

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from ..common import topics
from ..common.status import DiagnosticTypes, Tasks, diagnostic_array

TYPES = DiagnosticTypes(DiagnosticArray, DiagnosticStatus, KeyValue, level=int)


class Diagnostics:
    """``publish()`` puts the statuses on /diagnostics (called on the schedule's thread)."""

    def __init__(self, tasks: Tasks) -> None:
        self.tasks = tasks
        self._name = rospy.get_name().lstrip("/")
        self._pub = rospy.Publisher(topics.DIAGNOSTICS, DiagnosticArray, queue_size=10)

    def publish(self) -> None:
        try:
            self._pub.publish(diagnostic_array(self.tasks, TYPES, self._name, rospy.Time.now()))
        except (OSError, rospy.ROSException) as err:   # the master is gone: keep going
            rospy.logdebug_throttle(10.0, "diagnostics not published: %s", err)
