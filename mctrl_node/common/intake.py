"""Commands from ROS into the core: the checks and warnings both nodes give.

Each method stores a command in the ``Drive``, pokes the keepalive writer so the frame
goes out at once, and returns the warnings to log (throttled by the node, in its ROS's
way), each as ``(key, text)``: one throttle per key.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple

from ..core import chassis, ctrlcmd, joints, kinematics, protocol
from ..core.capture import CaptureWriter
from ..core.command import SOURCE_JOINTS, Drive
from ..core.keepalive import KeepaliveWriter
from ..core.settings import Settings

#: Seconds between two warnings of one kind.
WARN_PERIOD = 5.0
Warning = Tuple[str, str]
DISABLED = "ignored: motors are disabled (call ~set_motors_enabled true)"


def geometry_of(s: Settings) -> kinematics.Geometry:
    return kinematics.Geometry(s.wheel_diameter, s.gear_ratio, s.wheel_separation,
                               s.wheel_separation_multiplier, s.mm_per_count)


def limits_of(s: Settings) -> kinematics.Limits:
    return kinematics.Limits(s.max_linear_velocity, s.max_angular_velocity,
                             s.max_linear_acceleration, s.max_angular_acceleration)


def make_drive(s: Settings) -> Drive:
    """The command store for these settings."""
    return Drive(left_dir=s.left_dir, right_dir=s.right_dir, max_rpm=s.max_rpm,
                 cmd_timeout=s.cmd_timeout, front_bumper=s.front_bumper,
                 rear_bumper=s.rear_bumper, geometry=geometry_of(s), idle_mode=s.idle_mode,
                 limits=limits_of(s))


class Intake:
    """CtrlCmd entries and cmd_vel velocities into the drive, the frame out at once."""

    def __init__(self, drive: Drive, writer: KeepaliveWriter) -> None:
        self.drive = drive
        self.writer = writer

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
        if self.drive.set_wheel_rpm(req.left, req.right, now):
            self.writer.poke()
        else:
            out.append(("disabled", "CtrlCmd " + DISABLED))
        return out

    def cmd_vel(self, v: float, w: float, now: float,
                age: Optional[float] = None) -> List[Warning]:
        """``linear.x`` and ``angular.z`` of one cmd_vel message; ``age``, a stamped
        one's age by the node's clock (s): older than the command timeout, not obeyed."""
        if not (math.isfinite(v) and math.isfinite(w)):
            return [("nonfinite", "cmd_vel: rejected a non-finite command (linear.x={}, "
                     "angular.z={})".format(v, w))]
        timeout = self.drive.cmd_timeout
        if age is not None and 0 < timeout < age:
            return [("stale", "cmd_vel: ignored a command stamped {:.3f} s ago, older than "
                     "cmd_timeout ({} s): is the publisher's clock this node's (use_sim_time, "
                     "clocks in step)?".format(age, timeout))]
        if self.drive.set_body_velocity(v, w, now):
            self.writer.poke()
            return []
        return [("disabled", "cmd_vel " + DISABLED)]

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
        if self.drive.set_body_velocity(v, w, now, SOURCE_JOINTS):
            self.writer.poke()
            return got.warnings
        return got.warnings + [("disabled", "joint_commands " + DISABLED)]

    def set_enabled(self, enabled: bool, now: float) -> str:
        """What ~set_motors_enabled does; the text is its answer and its log line."""
        self.drive.set_enabled(enabled, now)
        self.writer.poke()
        return "motors enabled" if enabled else "motors disabled: coasting, commands ignored"


class Throttle:
    """Lets each kind of warning through at most once per ``period`` seconds."""

    def __init__(self, period: float = WARN_PERIOD) -> None:
        self.period = period
        self._last: Dict[str, float] = {}
        self._lock = threading.Lock()

    def due(self, warnings: List[Warning]) -> List[str]:
        """The texts of ``warnings`` whose kind has not been said for a period."""
        if not warnings:
            return []          # the command path, nearly always: no clock, no lock
        now = time.monotonic()
        out = []
        with self._lock:
            for key, text in warnings:
                if now - self._last.get(key, float("-inf")) >= self.period:
                    self._last[key] = now
                    out.append(text)
        return out


def capture_tap(cap: CaptureWriter, warn: Callable[[str], None]) -> Callable[[str, bytes], None]:
    """The link's tap into a capture file, saying once when the file reaches its cap."""
    def record(direction: str, data: bytes) -> None:
        was_capped = cap.capped
        cap.record(direction, data)
        if cap.capped and not was_capped:
            warn("capture {} reached its size cap (capture_max_mb, {:.0f} MiB): recording "
                 "stopped".format(
                cap.path, cap.max_bytes / (1024 * 1024)))
    return record


def settings_warnings(s: Settings) -> List[str]:
    """Settings that are legal but rarely what a user wants."""
    out = []
    if s.cmd_timeout <= 0:
        out.append("~cmd_timeout is 0: the command timeout is OFF; the robot keeps the last "
                   "command until told otherwise (the controller's own 500 ms watchdog still "
                   "needs our keepalive to stay quiet)")
    if s.rate < 1.0 / chassis.CONTROLLER_WATCHDOG:
        out.append("~rate {:.2f} Hz is below {:.0f} Hz: the controller stops the chassis "
                   "after {:.0f} ms without a frame".format(
                       s.rate, 1.0 / chassis.CONTROLLER_WATCHDOG,
                       chassis.CONTROLLER_WATCHDOG * 1000))
    if s.max_rpm > protocol.RPM_MAX:
        out.append("~max_rpm {} is above the protocol limit; using {}".format(
            s.max_rpm, protocol.RPM_MAX))
    return out


def description_warning(text: str, s: Settings) -> Optional[str]:
    """A robot_description whose wheels differ from what the odometry uses (or that is
    no URDF): one line that says so and what to do; None when it agrees."""
    # ROS 1's check only: the XML reader would cost the ROS 2 node memory
    from ..core import description

    try:
        lines = description.disagreements(text, s)
    except description.ModelError as err:
        return "robot_description {}: RViz cannot show the chassis".format(err)
    if not lines:
        return None
    return ("robot_description disagrees with this node's parameters: {}. RViz and "
            "odometry will not match: make the model with `mctrl-tool urdf` from the "
            "node's parameter file (docs/description.md)".format("; ".join(lines)))


def feedback_warnings(prev, fb: protocol.Feedback) -> List[Warning]:
    """The RC transmitter taking over, or a motor driver lost: once per change."""
    if prev is not None and prev.comm1 == fb.comm1:
        return []
    out: List[Warning] = []
    if fb.rc_active and (prev is None or not prev.rc_active):
        out.append(("rc", "the RC transmitter has taken control of the chassis: ROS "
                    "commands are overridden"))
    lost = [name for name, down in zip(chassis.WHEELS, fb.driver_lost) if down]
    if lost:
        out.append(("driver", "motor driver(s) {} lost communication".format(", ".join(lost))))
    return out


def started_line(s: Settings, python: str) -> str:
    """The node's first info line: what it drives and how."""
    return ("MCtrlNode: {} at {} baud, directions left {:+d} right {:+d}, keepalive {:.1f} Hz, "
            "command timeout {:.2f} s; Python {}".format(s.port, s.baud, s.left_dir,
                                                         s.right_dir, s.rate, s.cmd_timeout,
                                                         python))
