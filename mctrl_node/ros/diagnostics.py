"""/diagnostics through diagnostic_updater: the statuses of ``common.status``, published
on the schedule of ``common.schedule`` (every ``~diagnostic_period``, and at once when
the serial link's level changes)."""
from __future__ import annotations

from typing import Callable, Optional

import diagnostic_updater
import rospy

from ..common.schedule import Schedule
from ..common.status import Status, Tasks
from ..core import protocol
from ..core.command import Drive
from ..core.link import SerialLink
from ..core.odometry import Odometry
from ..core.settings import Settings


class _Updater(diagnostic_updater.Updater):
    """diagnostic_updater.Updater that reads ~diagnostic_period once, at start.

    The stock one asks the master 4 times a second (an XML-RPC call each time when the
    parameter is not set) and stops publishing when the master is away.
    """

    def __init__(self, period: float) -> None:
        super().__init__()
        self.period = period

    def _check_diagnostic_period(self) -> None:
        pass


def wrapped(fill: Callable[[Status], Status], name: str):
    """A diagnostic_updater task that copies what ``fill`` says into its wrapper."""
    def task(stat: diagnostic_updater.DiagnosticStatusWrapper):
        st = fill(Status(name))
        stat.summary(st.level, st.message)
        for key, value in st.values:
            stat.add(key, value)
        return stat
    return task


class Diagnostics:
    """The statuses on /diagnostics, from the schedule's thread."""

    def __init__(self, s: Settings, link: SerialLink, drive: Drive,
                 odometry: Odometry,
                 feedback: Callable[[], Optional[protocol.Feedback]],
                 missed: Callable[[], int] = lambda: 0) -> None:
        self.tasks = Tasks(s, link, drive, odometry, feedback, missed)
        period = float(rospy.get_param("~diagnostic_period", 1.0))
        self.schedule = Schedule(self.tasks, period, s.feedback_timeout, self._publish)
        self.updater = _Updater(self.schedule.period)
        self.updater.setHardwareID("F407 motion controller on {}".format(s.port))
        for name, fill in self.tasks.by_name():
            self.updater.add(name, wrapped(fill, name))
        self.start, self.stop = self.schedule.start, self.schedule.stop
        self.poke, self.on_frame = self.schedule.poke, self.schedule.on_frame

    def _publish(self) -> None:
        try:
            self.updater.force_update()
        except (OSError, rospy.ROSException) as err:   # the master is gone: keep going
            rospy.logdebug_throttle(10.0, "diagnostics not published: %s", err)
