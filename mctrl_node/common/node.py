"""What both ROS generations' nodes do, as one ROS-free part: the core wired to a node.

``NodeCore`` is built once from the settings and handed plain callables: how the node
logs and tells time (``Ways``), then, once the parts they read exist, its publishers
(``Outputs``). It holds the core's parts (drive, link, writer, intake, odometry), the
command callbacks in ROS-free form, the warning throttle, what each feedback frame sets
off, the motion state and its stall rule, the diagnostics schedule, the start order and
the stop frame. A generation's ``Driver`` is a small node class that holds one and adds
only what is its ROS's: publishers, subscriptions, services (``ros.node``,
``ros2.node``). Adding a command path is a method here and one subscription per
generation.

Each feedback frame takes one path, owned here: stamped, the odometry advanced, the stall
rule and the motion state run, and only then the messages filled; no safety decision
waits on a publisher. Every thread and callback runs under one ``faults.FaultWatch``: a
fault is caught, said and dropped; a lasting one refuses every command, puts a stop
frame on the wire at once, says ``internal_fault`` and ends the node through
``on_fatal``, which each generation sets (docs/safety.md).
"""
from __future__ import annotations

import logging
import threading
import time
from typing import Callable, Iterable, List, NamedTuple, Optional, Sequence, Tuple

import serial

from ..core import motion, protocol
from ..core.capture import CaptureWriter
from ..core.faults import FaultWatch
from ..core.frame_clock import LEARN, FrameClock
from ..core.settings import Settings
from .driver import CoreParts, limits_of
from .fault_end import FaultEnd
from .motion_watch import MotionWatch
from .ros_time import RosTime
from .schedule import Schedule
from .state import StateFeed, feedback_warnings
from .status import Tasks
from .throttle import Throttle, Warning


class Ways(NamedTuple):
    """How one node logs and tells time, as its ROS does it."""

    info: Callable[[str], None]
    warn: Callable[[str], None]
    #: Where the link's Python log records (port lost, open again) go.
    link_log: logging.Logger
    #: The ROS clock now (sim time too), ns.
    now_ns: Callable[[], int]
    voice: motion.Voice = motion.DEFAULT_VOICE
    #: Whether the ROS clock is the wall clock now (no sim time): stamps are then the
    #: wall time less the frame's age, with no readings kept.
    wall: Callable[[], bool] = lambda: False
    #: How the node logs an error (an internal fault, with its traceback); warn if None.
    error: Optional[Callable[[str], None]] = None


class Outputs(NamedTuple):
    """What a node publishes with, made from the parts (``NodeCore.attach``)."""

    #: The per-frame publishers (DriverEncounterS, odom, TF, ...).
    state: StateFeed
    #: Publishes ``motion_state`` (latched): called whenever it changes.
    motion: Callable[[motion.MotionState], None]
    #: Publishes the statuses on /diagnostics: called on the schedule's thread.
    diagnostics: Callable[[], None]


class NodeCore:
    """The core bound to a node: commands in, frames out, the state published."""

    def __init__(self, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter], ways: Ways) -> None:
        self.settings = s
        self.ways = ways
        error = ways.error or ways.warn
        self.faults = FaultWatch(error)
        # Frames (stops until a command comes) go out from here on: the chassis hears
        # from us before the publishers are set up.
        self.parts = c = CoreParts(s, self._on_frame, self._on_connection, ways.warn,
                                   ways.link_log, opened, capture, ways.voice, self.faults)
        self.drive, self.link, self.writer = c.drive, c.link, c.writer
        self.intake, self.odometry = c.intake, c.odometry
        self.throttle = Throttle()
        self.frame_clock = FrameClock(protocol.frame_time(protocol.FEEDBACK_LEN, s.baud))
        self._from_line: Optional[bool] = None     # what the last frame's stamp was
        self.ros_time = RosTime(ways.now_ns, wall=ways.wall)
        self.feedback: Optional[protocol.Feedback] = None
        self.outputs: Optional[Outputs] = None
        self._shut = False
        self._life = threading.RLock()      # start and shutdown, one at a time
        self.motion = MotionWatch(s, self.link, self.drive, self.writer, self.odometry,
                                  lambda: self.feedback, ways.warn, ways.info, ways.voice)
        self.tasks = Tasks(s, self.link, self.drive, self.odometry, lambda: self.feedback,
                           self.missed, lambda: self.motion.state, self.frame_clock,
                           self.faults, ways.voice)
        # Not started until start(); a poke before then (the port closing on a failed
        # start) only sets its event. Its first run publishes the first motion state.
        self.schedule = Schedule(self.tasks, s.diagnostic_period, s.feedback_timeout,
                                 self._on_schedule,
                                 lambda err: self.faults.caught("diagnostics", err))
        #: A lasting fault's end; each generation sets its ``on_fatal``.
        self.fault_end = FaultEnd(self.drive, self.link, c.stop, error,
                                  (self.motion.check, self._on_schedule))
        self.faults.on_lasting = self.fault_end

    def attach(self, make: Callable[["NodeCore"], Outputs]) -> None:
        """The node's publishers, made from the parts; when they cannot be, the stop
        frame and the port released (the node will not run)."""
        try:
            self.outputs = make(self)
        except Exception:
            self.parts.close()
            raise
        self.motion.publish = self.outputs.motion

    def missed(self) -> int:
        """Messages of the per-frame topics that subscribers not reading missed."""
        return self.outputs.state.missed() if self.outputs is not None else 0

    # --- start ---------------------------------------------------------------------------
    def start(self, subscribe: Callable[[], None]) -> None:
        """The link read, then ``subscribe`` (the commands last: one is obeyed only once
        the way out is in place; subscribed before the publishers, a command drove while
        they were made, and a signal then left the node hung without its stop frame),
        then the diagnostics. Nothing, once shut down: a signal's shutdown can come
        while the node is still being made (ROS 1 runs it on a thread of its own)."""
        with self._life:
            if self._shut:
                return
            self.link.start()
            subscribe()
            self.schedule.start()

    def say(self, warnings: List[Warning]) -> None:
        """Log each warning, at most once per WARN_PERIOD for its kind."""
        for text in self.throttle.due(warnings):
            self.ways.warn(text)

    # --- ROS -> wire ---------------------------------------------------------------------
    def on_ctrlcmd(self, entries: Iterable[Tuple[int, int]]) -> None:
        """The (add, rpm) pairs of one CtrlCmd message."""
        with self.faults.guard("CtrlCmd"):
            self.say(self.intake.ctrlcmd(entries, time.monotonic()))

    def on_cmd_vel(self, v: float, w: float, age: Optional[float] = None) -> None:
        """``linear.x`` and ``angular.z`` of one cmd_vel; ``age`` of a stamped one."""
        with self.faults.guard("cmd_vel"):
            self.say(self.intake.cmd_vel(v, w, time.monotonic(), age))

    def on_joint_commands(self, names: Sequence[str], velocities: Sequence[float]) -> None:
        """``name`` and ``velocity`` (rad/s) of one JointState wheel command."""
        with self.faults.guard("joint_commands"):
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
        with self.faults.guard("set_motors_enabled"):
            text = self.intake.set_enabled(enabled, time.monotonic())
            self.ways.info(self.ways.voice.private + "set_motors_enabled: " + text)
            self.motion.check()
            return text
        return self.fault_answer()

    def clear_fault(self) -> Tuple[bool, str]:
        """~clear_fault: whether the chassis can move now, and the answer (also logged).
        An internal fault is not cleared: the node ends for it."""
        with self.faults.guard("clear_fault"):
            can_move, text = self.motion.clear()
            self.ways.info(self.ways.voice.private + "clear_fault: " + text)
            return can_move, text
        return False, self.fault_answer()

    def reset_odometry(self) -> None:
        """~reset_odometry: the pose is zero from the next frame on."""
        with self.faults.guard("reset_odometry"):
            self.odometry.request_reset()
            self.ways.info(self.ways.voice.private + "reset_odometry: pose reset to zero")

    def fault_answer(self) -> str:
        """What a service whose work faulted answers."""
        return "internal fault: {} (the log has the traceback)".format(self.faults.last)

    def apply_settings(self, new: Settings) -> None:
        """Live parameters changed (already checked): from the next frame on."""
        with self.faults.guard("parameters"):
            self._apply(new)

    def _apply(self, new: Settings) -> None:
        self.settings = new
        self.drive.set_limits(new.max_rpm, new.cmd_timeout, limits_of(new))
        self.writer.poke()
        self.ways.info("parameters changed: max_rpm {}, cmd_timeout {} s, cmd_vel limits "
                       "{}".format(new.max_rpm, new.cmd_timeout, limits_of(new)))

    def _on_connection(self, up: bool) -> None:
        self.motion.stall.reset()  # what the wheels did before the gap says nothing now
        self.frame_clock.reset()   # a new connection: the controller's timer learnt again
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command
        self.schedule.poke()

    def _on_schedule(self) -> None:
        """The diagnostics thread's wakeup: the link's level changed or a period passed."""
        self.motion.check()
        if self.outputs is not None:
            self.outputs.diagnostics()

    # --- wire -> ROS ---------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, read_at: float) -> None:
        """One frame read at ``read_at`` (the reader's thread, under its guard), stamped
        with when the controller sent it (the frame clock's line; the read time until it
        is learnt): the odometry advanced, the stall rule and the motion state, then the
        messages, all at that time."""
        prev = self.feedback
        self.feedback = fb
        stamp = self.frame_clock.stamp(read_at)
        if stamp.from_line != self._from_line:
            self._from_line = stamp.from_line
            self.ways.info(stamp_source(stamp.from_line, self.frame_clock))
        t = stamp.t
        odom = self.odometry.update(fb.encoders, t)
        self.motion.on_frame(fb, t)
        self.schedule.on_frame()
        if self.outputs is not None:    # attached: the messages, from what was worked out
            self.outputs.state.on_frame(fb, t, self.ros_time.now_at(t), odom)
        warnings = feedback_warnings(prev, fb)
        if warnings:                    # nearly never: the throttle is not asked
            self.say(warnings)

    # --- faults of our own ---------------------------------------------------------------
    @property
    def fault(self) -> str:
        """The lasting internal fault that ends the node ("" while there is none)."""
        return self.drive.gate.fault

    # --- exit ----------------------------------------------------------------------------
    def shutdown(self) -> Optional[bool]:
        """Write a stop frame and flush it; no thread writes after it. Whether the frame
        reached the port; None when it was shut down before."""
        with self._life:
            if self._shut:
                return None
            self._shut = True
            sent = self.parts.close()
        self.schedule.stop()
        self.fault_end.join()
        return sent


def stamp_source(from_line: bool, clock: FrameClock) -> str:
    """What the stamps are from now on, said when that changes."""
    if from_line and clock.period is not None:
        return ("stamps: the controller's timer (a frame every {:.2f} ms, learnt from the "
                "arrivals)".format(clock.period * 1000.0))
    return ("stamps: the time each frame was read, until the controller's timer is "
            "learnt (about {:g} s of frames)".format(LEARN))


#: The last line a node says, after its stop frame.
GOODBYE = "stop frame sent, serial port closed"
