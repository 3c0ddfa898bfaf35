"""The driver core assembled for a node, the same on both ROS generations.

From the settings: the command store, the serial link (adopting the port claimed before
the node joined the graph), the keepalive writer (started at once, so the chassis hears
stop frames before anything of ROS is up), the command intake and the odometry. The
node hands in its callbacks and its ways of logging. The calibration tool builds its
``Drive`` and geometry here too, so it drives as the node would.
"""
from __future__ import annotations

import logging
from typing import Callable, Optional

import serial

from ..core import kinematics, motion, protocol
from ..core.capture import CaptureWriter
from ..core.command import Drive
from ..core.covariance import ErrorModel
from ..core.faults import FaultWatch
from ..core.keepalive import KeepaliveWriter
from ..core.link import FrameCallback, SerialLink, StateCallback
from ..core.odometry import Odometry
from ..core.settings import Settings
from .intake import Intake


def geometry_of(s: Settings) -> kinematics.Geometry:
    """The wheels and track the odometry and cmd_vel use."""
    return kinematics.Geometry(s.wheel_diameter, s.gear_ratio, s.wheel_separation,
                               s.wheel_separation_multiplier, s.mm_per_count,
                               s.left_wheel_radius_multiplier, s.right_wheel_radius_multiplier)


def limits_of(s: Settings) -> kinematics.Limits:
    """cmd_vel's velocity and acceleration limits."""
    return kinematics.Limits(s.max_linear_velocity, s.max_angular_velocity,
                             s.max_linear_acceleration, s.max_angular_acceleration)


def error_model(s: Settings) -> ErrorModel:
    """The odometry's random errors the covariance is propagated from."""
    return ErrorModel(s.odom_travel_variance, s.odom_turn_variance)


def make_drive(s: Settings) -> Drive:
    """The command store for these settings."""
    return Drive(left_dir=s.left_dir, right_dir=s.right_dir, max_rpm=s.max_rpm,
                 cmd_timeout=s.cmd_timeout, front_bumper=s.front_bumper,
                 rear_bumper=s.rear_bumper, geometry=geometry_of(s), idle_mode=s.idle_mode,
                 limits=limits_of(s), swap_sides=s.swap_sides)


def make_odometry(s: Settings, geometry: Optional[kinematics.Geometry] = None) -> Odometry:
    """The odometry for these settings (``geometry`` in place of theirs: a calibration
    under way), as the node counts: the one way the node, calibrate and the panel make it."""
    return Odometry(geometry_of(s) if geometry is None else geometry, left_dir=s.left_dir,
                    right_dir=s.right_dir, max_rpm=min(abs(s.max_rpm), protocol.RPM_MAX),
                    swap_sides=s.swap_sides, model=error_model(s))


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


class CoreParts:
    """Drive, link, writer, intake and odometry; ``close()`` writes the stop frame."""

    def __init__(self, s: Settings, on_frame: FrameCallback, on_connection: StateCallback,
                 warn: Callable[[str], None], link_log: logging.Logger,
                 opened: Optional[serial.Serial] = None,
                 capture: Optional[CaptureWriter] = None,
                 voice: motion.Voice = motion.DEFAULT_VOICE,
                 faults: Optional[FaultWatch] = None) -> None:
        self.drive = make_drive(s)
        #: The braked stop frame, made once: the last frame, and a lasting fault's.
        self.stop = self.drive.stop_frame()
        self.capture = capture
        watch = faults if faults is not None else FaultWatch(warn)
        self.link = SerialLink(s.port, s.baud, on_frame=on_frame, on_connection=on_connection,
                               parser=protocol.FeedbackParser(s.feedback_length_bytes),
                               tap=None if capture is None else capture_tap(capture, warn),
                               logger=link_log,
                               on_fault=lambda err: watch.caught("reader", err))
        if opened is not None:
            if opened.port == s.port and opened.baudrate == s.baud:
                self.link.adopt(opened)
            else:   # the early reader and ROS disagreed: never keep a port not ours
                opened.close()
                warn("the port claimed at start ({} at {} baud) is not the one the "
                     "parameters name ({} at {} baud): released it; please report the "
                     "command line".format(opened.port, opened.baudrate, s.port, s.baud))
        self.writer = KeepaliveWriter(self.drive, self.link.write,
                                      lambda: self.link.connected_since, rate=s.rate,
                                      min_gap=protocol.frame_time(protocol.CMD_LEN, s.baud),
                                      on_fault=lambda err: watch.caught("writer", err))
        self.writer.start()
        self.intake = Intake(self.drive, self.writer, voice)
        self.odometry = make_odometry(s)

    def close(self) -> bool:
        """Write a braked stop frame and flush it, then stop the writer: nothing is
        written after it. True when the frame reached the port."""
        sent = self.link.close(final=self.stop)
        self.writer.stop()
        if self.capture is not None:
            self.capture.close()
        return sent


def open_capture(s: Settings, say: Callable[[str], None]) -> Optional[CaptureWriter]:
    """The capture file the ``capture`` parameter names (None when it is off); ``say``
    logs that it records. OSError when it cannot be written."""
    if not s.capture:
        return None
    cap = CaptureWriter(s.capture, port=s.port, baud=s.baud,
                        max_bytes=int(s.capture_max_mb * 1024 * 1024))
    say("capturing the serial traffic to {} (cap {:.0f} MiB)".format(s.capture,
                                                                     s.capture_max_mb))
    return cap
