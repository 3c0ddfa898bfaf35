"""The motion state, kept for a node: the stall rule on each frame, the reasons the
chassis will not move, published whenever they change. ROS-free: the node hands in
how to publish and how to log.

Called from the link's reader (each frame), the diagnostics schedule (the link's level
changed, the feedback went stale) and the services and transitions that change the
gate; one lock keeps them in order, and a state is published only when it differs from
the last one.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional, Tuple

from ..core import health, motion, protocol
from ..core.command import Drive
from ..core.keepalive import KeepaliveWriter
from ..core.link import SerialLink
from ..core.odometry import Odometry
from ..core.settings import Settings
from ..core.stall import StallWatch

Publish = Callable[[motion.MotionState], None]


class MotionWatch:
    """What stops the chassis, from the driver's parts; ``state`` is the latest."""

    def __init__(self, s: Settings, link: SerialLink, drive: Drive, writer: KeepaliveWriter,
                 odometry: Odometry, feedback: Callable[[], Optional[protocol.Feedback]],
                 warn: Callable[[str], None], info: Callable[[str], None],
                 voice: motion.Voice) -> None:
        self.s, self.link, self.drive, self.writer = s, link, drive, writer
        self.odometry, self.feedback = odometry, feedback
        self._warn, self._info = warn, info
        self.voice = voice
        self.stall = StallWatch(s.stall_rpm, s.stall_timeout)
        self.publish: Optional[Publish] = None
        self.state: Optional[motion.MotionState] = None
        self._key: Optional[Tuple] = None
        self._lock = threading.Lock()

    def on_frame(self, fb: protocol.Feedback, t: float) -> None:
        """One feedback frame (the reader's thread): the stall rule, then the state."""
        stall = self.stall.on_frame(t, self.drive, self.odometry)
        if stall is not None:
            self.writer.poke()            # the stop frame at once
            self._warn(motion.words(motion.STALLED, self.voice, stall=stall.sentence()))
        gate = self.drive.gate
        key = (gate.stalled, gate.held, gate.enabled, fb.comm1, fb.obstacle)
        if key != self._key:              # the frames' path, nearly always: nothing new
            self._key = key
            self.check()

    def clear(self) -> Tuple[bool, str]:
        """~clear_fault: whether the chassis can move now, and what was cleared and what
        still holds it."""
        stall = self.stall.sentence(self.drive)
        cleared = self.drive.clear_stall()
        self.stall.reset()
        self.writer.poke()
        state = self.check()
        what = "cleared the stall ({})".format(stall) if cleared else "no fault to clear"
        if state.can_move:
            return True, what + "; the chassis can move"
        return False, what + "; still holding the chassis: " + state.detail

    def check(self) -> motion.MotionState:
        """The state now; published (and a change of it logged) when it differs."""
        with self._lock:
            state = self.assess()
            if state != self.state:
                self._said(self.state, state)
                self.state = state
                if self.publish is not None:
                    self.publish(state)
        return state

    def assess(self) -> motion.MotionState:
        """Every reason the chassis will not move now (``motion.assess``)."""
        fb, gate, link = self.feedback(), self.drive.gate, self.link
        fresh = health.fresh(link.heard_at(), time.monotonic(), self.s.feedback_timeout)
        inputs = motion.from_feedback(fb, link.connected, fresh, gate,
                                      self.stall.sentence(self.drive),
                                      (self.s.front_bumper, self.s.rear_bumper))
        return motion.assess(inputs, self.voice, self.s.port)

    def _said(self, before: Optional[motion.MotionState], now: motion.MotionState) -> None:
        if before is not None and motion.STALLED in before.reasons and \
                motion.STALLED not in now.reasons:
            self.stall.reset()
            self._info("stall cleared: commands are obeyed again")
