"""The node's shape, the same on both ROS generations: the core wired to ROS.

``BaseDriver`` holds what both nodes do: the core's parts (drive, link, writer, intake,
odometry), the command callbacks in ROS-free form, the warning throttle, what each
feedback frame sets off, the motion state and its stall rule, the diagnostics schedule,
the start order and the shutdown.
A generation's ``Driver`` subclasses it and adds only what is its ROS's: its log, its
clock, its publishers, subscriptions and services (``ros.node.Driver``,
``ros2.node.Driver``). Adding a command path is a method here and one subscription per
generation.
"""
from __future__ import annotations

import logging
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import serial

from ..core import protocol
from ..core.capture import CaptureWriter
from ..core.motion import MotionState
from ..core.settings import Settings
from .driver import CoreParts, limits_of
from .motion_watch import MotionWatch
from .schedule import Schedule
from .state import StateFeed, feedback_warnings
from .status import Tasks
from .throttle import Throttle, Warning


class BaseDriver:
    """The core bound to a ROS node; the hooks below are the generation's."""

    #: How the node's private names are written in its log (``~name``, ``~/name``).
    PRIVATE = "~"

    def __init__(self, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter]) -> None:
        self.settings = s
        # Frames (stops until a command comes) go out from here on: the chassis hears
        # from us before the publishers are set up.
        self.core = c = CoreParts(s, self._on_frame, self._on_connection, self.warn,
                                  self.link_logger(), opened, capture, self.PRIVATE,
                                  self.refusal_texts())
        self.drive, self.link, self.writer = c.drive, c.link, c.writer
        self.intake, self.odometry = c.intake, c.odometry
        self.throttle = Throttle()
        self.feedback: Optional[protocol.Feedback] = None
        self._shut = False
        self.motion = MotionWatch(s, self.link, self.drive, self.writer, self.odometry,
                                  lambda: self.feedback, self.warn, self.info, self.PRIVATE,
                                  self.motion_texts())
        self.tasks = Tasks(s, self.link, self.drive, self.odometry, lambda: self.feedback,
                           self.missed, lambda: self.motion.state)
        # Not started until start(); a poke before then (the port closing on a failed
        # start) only sets its event. Its first run publishes the first motion state.
        self.schedule = Schedule(self.tasks, s.diagnostic_period, s.feedback_timeout,
                                 self._on_schedule)
        try:
            self.state = self.make_state()
            self.motion.publish = self.make_motion_publisher()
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

    def make_motion_publisher(self) -> Callable[[MotionState], None]:
        """What publishes ``motion_state`` (latched): called whenever it changes."""
        raise NotImplementedError

    def subscribe(self) -> None:
        """The command subscriptions and the services."""
        raise NotImplementedError

    def refusal_texts(self) -> Dict[str, str]:
        """The generation's own words for a refused command (``intake.REFUSED``'s keys)."""
        return {}

    def motion_texts(self) -> Dict[str, str]:
        """The generation's own words for a reason (``motion.DETAILS``' keys)."""
        return {}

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
        self.before_start()
        self.link.start()
        # The commands last: one is obeyed only once the way out (ROS 1's shutdown hook)
        # is in place. Subscribed before the publishers, a command drove while they were
        # made, and a signal then left the node hung without its stop frame (tried:
        # test/ros/test_faults.py, stop on exit, 1 run in 20).
        self.subscribe()
        self.schedule.start()

    def say(self, warnings: List[Warning]) -> None:
        """Log each warning, at most once per WARN_PERIOD for its kind."""
        for text in self.throttle.due(warnings):
            self.warn(text)

    # --- ROS -> wire ---------------------------------------------------------------------
    def on_ctrlcmd(self, entries: Iterable[Tuple[int, int]]) -> None:
        """The (add, rpm) pairs of one CtrlCmd message."""
        self.say(self.intake.ctrlcmd(entries, time.monotonic()))

    def on_cmd_vel(self, v: float, w: float, age: Optional[float] = None) -> None:
        """``linear.x`` and ``angular.z`` of one cmd_vel; ``age`` of a stamped one."""
        self.say(self.intake.cmd_vel(v, w, time.monotonic(), age))

    def on_joint_commands(self, names: Sequence[str], velocities: Sequence[float]) -> None:
        """``name`` and ``velocity`` (rad/s) of one JointState wheel command."""
        self.say(self.intake.joint_commands(names, velocities, self.settings.joint_names,
                                            time.monotonic()))

    def set_active(self, active: bool) -> None:
        """A managed node's activate / deactivate: inactive, the keepalive sends braked
        stop frames (the next one at once) and the drive refuses commands."""
        self.drive.set_held(not active)
        self.writer.poke()
        self.motion.check()

    def set_motors_enabled(self, enabled: bool) -> str:
        """~set_motors_enabled: its answer, also logged."""
        text = self.intake.set_enabled(enabled, time.monotonic())
        self.info(self.PRIVATE + "set_motors_enabled: " + text)
        self.motion.check()
        return text

    def clear_fault(self) -> Tuple[bool, str]:
        """~clear_fault: whether the chassis can move now, and the answer (also logged)."""
        can_move, text = self.motion.clear()
        self.info(self.PRIVATE + "clear_fault: " + text)
        return can_move, text

    def reset_odometry(self) -> None:
        self.state.reset_odometry()
        self.info(self.PRIVATE + "reset_odometry: pose reset to zero")

    def apply_settings(self, new: Settings) -> None:
        """Live parameters changed (already checked): from the next frame on."""
        self.settings = new
        self.drive.set_limits(new.max_rpm, new.cmd_timeout, limits_of(new))
        self.writer.poke()
        self.info("parameters changed: max_rpm {}, cmd_timeout {} s, cmd_vel limits "
                  "{}".format(new.max_rpm, new.cmd_timeout, limits_of(new)))

    def _on_connection(self, up: bool) -> None:
        self.motion.rule.reset()  # what the wheels did before the gap says nothing now
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command
        self.schedule.poke()

    def _on_schedule(self) -> None:
        """The diagnostics thread's wakeup: the link's level changed or a period passed."""
        self.motion.check()
        self._publish_diagnostics()

    # --- wire -> ROS ---------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, t: float) -> None:
        prev = self.feedback
        self.feedback = fb
        if not self.publish_frame(fb, t):
            return
        self.schedule.on_frame()
        self.motion.on_frame(fb, t)
        self.say(feedback_warnings(prev, fb))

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
