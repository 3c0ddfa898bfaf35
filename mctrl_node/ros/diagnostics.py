"""/diagnostics through diagnostic_updater: the statuses of ``common.status``, published
on the schedule of ``common.schedule`` (every ``~diagnostic_period``, and at once when
the serial link's level changes: the node calls ``publish``)."""
from __future__ import annotations

from typing import Callable

import diagnostic_updater
import rospy

from ..common.status import Status, Tasks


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
    """``publish()`` puts the statuses on /diagnostics (called on the schedule's thread)."""

    def __init__(self, tasks: Tasks, period: float) -> None:
        self.tasks = tasks
        self.updater = _Updater(period)
        self.updater.setHardwareID("F407 motion controller on {}".format(tasks.s.port))
        for name, fill in self.tasks.by_name():
            self.updater.add(name, wrapped(fill, name))

    def publish(self) -> None:
        try:
            self.updater.force_update()
        except (OSError, rospy.ROSException) as err:   # the master is gone: keep going
            rospy.logdebug_throttle(10.0, "diagnostics not published: %s", err)
