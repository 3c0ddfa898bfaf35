"""The node's shape, the same on both ROS generations: the core wired to ROS.

``DriverNode`` holds what both nodes do: the core (drive, link, writer, intake,
odometry), the command callbacks in ROS-free form, the warning throttle, what each
feedback frame sets off, the diagnostics schedule, the start order and the shutdown.
A generation's node subclasses it and adds only what is its ROS's: its log, its clock,
its publishers, subscriptions and services (``ros.node.MCtrlNode``, ``ros2.node.Driver``).
Adding a command path is a method here and one subscription per generation.
"""
from __future__ import annotations

import logging
import platform
import time
from typing import Any, Callable, Iterable, List, Optional, Sequence, Tuple

import serial

from ..core import protocol
from ..core.capture import CaptureWriter
from ..core.settings import Settings
from . import intake
from .driver import DriverCore
from .schedule import Schedule
from .state import StateFeed
from .status import Tasks


class DriverNode:
    """The core bound to a ROS node; the hooks below are the generation's."""

    #: How the node's private names are written in its log (``~name``, ``~/name``).
    PRIVATE = "~"
    #: After a command's topic, while a managed node is not active.
    INACTIVE = " not obeyed: the node is inactive, its motors braked (activate it)"

    def __init__(self, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter]) -> None:
        self.settings = s
        # Frames (stops until a command comes) go out from here on: the chassis hears
        # from us before the publishers are set up.
        self.core = c = DriverCore(s, self._on_frame, self._on_connection, self.warn,
                                   self.link_logger(), opened, capture)
        self.drive, self.link, self.writer = c.drive, c.link, c.writer
        self.intake, self.odometry = c.intake, c.odometry
        self.throttle = intake.Throttle()
        self.feedback: Optional[protocol.Feedback] = None
        #: Commands are obeyed (an unmanaged node always; a managed one when active).
        self.active = True
        self._shut = False
        self.tasks = Tasks(s, self.link, self.drive, self.odometry, lambda: self.feedback,
                           self.missed)
        # Not started until start(); a poke before then (the port closing on a failed
        # start) only sets its event.
        self.schedule = Schedule(self.tasks, self.diagnostic_period(), s.feedback_timeout,
                                 lambda: self._publish_diagnostics())
        try:
            self.state = self.make_state()
            self._publish_diagnostics: Callable[[], None] = self.make_diagnostics(self.tasks)
        except Exception:
            self.core.close()      # a stop frame, the port released: the node will not run
            raise

    # --- the generation's ----------------------------------------------------------------
    def info(self, text: str) -> None:
        raise NotImplementedError

    def warn(self, text: str) -> None:
        raise NotImplementedError

    def link_logger(self) -> logging.Logger:
        """Where the link's Python log records (port lost, open again) go."""
        raise NotImplementedError

    def now(self) -> Any:
        """The stamp of a message published now, in the node's clock."""
        raise NotImplementedError

    def make_state(self) -> StateFeed:
        """The per-frame publishers (DriverEncounterS, odom, TF, ...)."""
        raise NotImplementedError

    def make_diagnostics(self, tasks: Tasks) -> Callable[[], None]:
        """What publishes the statuses on /diagnostics: called on the schedule's thread."""
        raise NotImplementedError

    def diagnostic_period(self) -> float:
        raise NotImplementedError

    def subscribe(self) -> None:
        """The command subscriptions and the services."""
        raise NotImplementedError

    def before_start(self) -> None:
        """What the generation checks or hooks up before the link starts."""

    def after_stop(self) -> None:
        """What the generation stops after the stop frame."""

    def missed(self) -> int:
        """Messages of the per-frame topics that subscribers not reading missed."""
        return self.state.missed()

    def goodbye(self, text: str) -> None:
        """The last line, said after the stop frame (ROS may be half shut down)."""
        self.info(text)

    # --- start ---------------------------------------------------------------------------
    def start(self) -> None:
        for text in intake.settings_warnings(self.settings):
            self.warn(text)
        self.before_start()
        self.link.start()
        # The commands last: one is obeyed only once the way out (ROS 1's shutdown hook)
        # is in place. Subscribed before the publishers, a command drove while they were
        # made, and a signal then left the node hung without its stop frame (tried:
        # test/ros/test_faults.py, stop on exit, 1 run in 20).
        self.subscribe()
        self.schedule.start()
        self.info(intake.started_line(self.settings, platform.python_version()))

    def say(self, warnings: List[intake.Warning]) -> None:
        """Log each warning, at most once per WARN_PERIOD for its kind."""
        for text in self.throttle.due(warnings):
            self.warn(text)

    # --- ROS -> wire ---------------------------------------------------------------------
    def on_ctrlcmd(self, entries: Iterable[Tuple[int, int]]) -> None:
        """The (add, rpm) pairs of one CtrlCmd message."""
        if not self.active:
            return self.say([("inactive", "CtrlCmd" + self.INACTIVE)])
        self.say(self.intake.ctrlcmd(entries, time.monotonic()))

    def on_cmd_vel(self, v: float, w: float, age: Optional[float] = None) -> None:
        """``linear.x`` and ``angular.z`` of one cmd_vel; ``age`` of a stamped one."""
        if not self.active:
            return self.say([("inactive", "cmd_vel" + self.INACTIVE)])
        self.say(self.intake.cmd_vel(v, w, time.monotonic(), age))

    def on_joint_commands(self, names: Sequence[str], velocities: Sequence[float]) -> None:
        """``name`` and ``velocity`` (rad/s) of one JointState wheel command."""
        if not self.active:
            return self.say([("inactive", "joint_commands" + self.INACTIVE)])
        self.say(self.intake.joint_commands(names, velocities, self.settings.joint_names,
                                            time.monotonic()))

    def set_active(self, active: bool) -> None:
        """A managed node's activate / deactivate: inactive, the keepalive sends braked
        stop frames (the next one at once) and commands are not obeyed."""
        self.active = active
        self.drive.set_held(not active)
        self.writer.poke()

    def set_motors_enabled(self, enabled: bool) -> str:
        """~set_motors_enabled: its answer, also logged."""
        text = self.intake.set_enabled(enabled, time.monotonic())
        self.info(self.PRIVATE + "set_motors_enabled: " + text)
        return text

    def reset_odometry(self) -> None:
        self.state.reset_odometry()
        self.info(self.PRIVATE + "reset_odometry: pose reset to zero")

    def apply_settings(self, new: Settings) -> None:
        """Live parameters changed (already checked): from the next frame on."""
        self.settings = new
        self.drive.set_limits(new.max_rpm, new.cmd_timeout, intake.limits_of(new))
        self.writer.poke()
        self.info("parameters changed: max_rpm {}, cmd_timeout {} s, cmd_vel limits "
                  "{}".format(new.max_rpm, new.cmd_timeout, intake.limits_of(new)))

    def _on_connection(self, up: bool) -> None:
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command
        self.schedule.poke()

    # --- wire -> ROS ---------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, t: float) -> None:
        prev = self.feedback
        self.feedback = fb
        if not self.publish_frame(fb, t):
            return
        self.schedule.on_frame()
        self.say(intake.feedback_warnings(prev, fb))

    def publish_frame(self, fb: protocol.Feedback, t: float) -> bool:
        """Publish what one frame sets off; False when ROS is shutting down."""
        self.state.on_frame(fb, t, self.now())
        return True

    # --- exit ----------------------------------------------------------------------------
    def shutdown(self, reason: str = "") -> None:
        """Write a stop frame and flush it; no thread writes after it."""
        if self._shut:
            return
        self._shut = True
        sent = self.core.close()
        self.schedule.stop()
        self.after_stop()
        if sent:
            self.goodbye("stop frame sent, serial port closed")
