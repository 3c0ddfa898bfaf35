"""Commands from ROS into the core: the checks and warnings both nodes give.

Each method stores a command in the ``Drive``, pokes the keepalive writer so the frame
goes out at once, and returns the warnings to log (throttled by the node, in its ROS's
way), each as ``(key, text)``. Whether a command is obeyed is the ``Drive``'s to say
(``Drive.gate``); the intake turns the reason it answers into the warning.
"""
from __future__ import annotations

from typing import Iterable, List, Optional, Sequence, Tuple

from ..core import ctrlcmd, joints, motion
from ..core.command import SOURCE_JOINTS, Drive
from ..core.keepalive import KeepaliveWriter
from . import topics
from .throttle import Warning


class Intake:
    """CtrlCmd entries and cmd_vel velocities into the drive, the frame out at once."""

    def __init__(self, drive: Drive, writer: KeepaliveWriter,
                 voice: motion.Voice = motion.DEFAULT_VOICE) -> None:
        self.drive = drive
        self.writer = writer
        self.refused = motion.refused(voice)

    def _stored(self, topic: str, reason: Optional[str]) -> List[Warning]:
        """The frame out when the command was stored; else the warning saying why not."""
        if reason is None:
            self.writer.poke()
            return []
        return [(reason, topic + self.refused[reason])]

    def ctrlcmd(self, entries: Iterable[Tuple[int, int]], now: float) -> List[Warning]:
        """``(add, rpm)`` pairs of one CtrlCmd message."""
        req = ctrlcmd.read_entries(entries)
        out: List[Warning] = []
        if req.unknown:
            out.append(("address", "CtrlCmd: ignoring address(es) {} (100/102 = left side, "
                        "101/103 = right side)".format(list(req.unknown[:5]))))
        if req.mismatched:
            out.append(("mismatch", "CtrlCmd: back wheel(s) {} differ from their side's front "
                        "(100/101): the controller drives whole sides, the front value is "
                        "used".format(list(req.mismatched))))
        if not req.is_command:
            return out
        limit = self.drive.max_rpm
        if any(rpm is not None and abs(rpm) > limit for rpm in (req.left, req.right)):
            out.append(("clamp", "CtrlCmd: VRPM beyond +-{} clamped".format(limit)))
        reason = self.drive.set_wheel_rpm(req.left, req.right, now)
        return out + self._stored(topics.CTRLCMD, reason)

    def cmd_vel(self, v: float, w: float, now: float,
                age: Optional[float] = None) -> List[Warning]:
        """``linear.x`` and ``angular.z`` of one cmd_vel message; ``age``, a stamped
        one's age by the node's clock (s): older than the command timeout, not obeyed."""
        timeout = self.drive.cmd_timeout
        if age is not None and 0 < timeout < age:
            return [("stale", "cmd_vel: ignored a command stamped {:.3f} s ago, older than "
                     "cmd_timeout ({} s): is the publisher's clock this node's (use_sim_time, "
                     "clocks in step)?".format(age, timeout))]
        reason = self.drive.set_body_velocity(v, w, now)
        if reason == motion.NOT_FINITE:
            return [(reason, "cmd_vel: rejected a non-finite command (linear.x={}, "
                     "angular.z={})".format(v, w))]
        return self._stored(topics.CMD_VEL, reason)

    def joint_commands(self, names: Sequence[str], velocities: Sequence[float],
                       joint_names: Sequence[str], now: float) -> List[Warning]:
        """One wheel velocity command (rad/s per joint, a ros2_control hardware
        interface's): as the body velocity it means, so cmd_vel's limits, ramp and
        timeout hold for it too."""
        got = joints.read(names, velocities, joint_names)
        if got.rejected:
            return got.warnings
        g = self.drive.geometry
        v, w = g.twist_for(*(joints.motor_rpm(side, g.gear_ratio) for side in got.sides))
        return got.warnings + self._stored(
            topics.JOINT_COMMANDS, self.drive.set_body_velocity(v, w, now, SOURCE_JOINTS))

    def set_enabled(self, enabled: bool, now: float) -> str:
        """What ~set_motors_enabled does; the text is its answer and its log line."""
        self.drive.set_enabled(enabled, now)
        self.writer.poke()
        return "motors enabled" if enabled else "motors disabled: coasting, commands ignored"
