"""Frames explained field by field, for ``mctrl-tool decode`` (no ROS).

A frame whose checksum or length byte is wrong is still explained: that is when a
technician needs to read it.
"""
from __future__ import annotations

from typing import List

from ..core import chassis
from ..core import protocol as p

STATES = {p.MOTOR_STOP: "Stop (braked)", p.MOTOR_RUN: "run", p.MOTOR_FREE: "Free (coast)",
          p.MOTOR_UNDOCUMENTED: "undocumented (10)"}
#: Words in an explanation that mark the frame as bad (exit status 1 of ``decode``).
BAD_MARKS = ("WRONG", "NOT ACCEPTED", "expected 0x{:02X}".format(p.CMD_LENGTH_BYTE))


class FrameError(ValueError):
    """Not a frame at all; the message says what was given and what a frame looks like."""


def explain(frame: bytes) -> List[str]:
    """Field-by-field lines for one control or feedback frame."""
    if frame[:2] == p.HEAD_CMD:
        return explain_command(frame)
    if frame[:2] == p.HEAD_FB:
        return explain_feedback(frame)
    raise FrameError("not a frame: it starts {} (control frames start {}, feedback {})".format(
        p.hexdump(frame[:2]) or "with nothing", p.hexdump(p.HEAD_CMD), p.hexdump(p.HEAD_FB)))


def is_bad(lines: List[str]) -> bool:
    """True when an explanation found a wrong checksum or length byte."""
    return any(mark in line for line in lines for mark in BAD_MARKS)


def _checksum_line(frame: bytes, size: int) -> str:
    if len(frame) != size:
        raise FrameError("{} bytes: a {} frame has {}".format(
            len(frame), "control" if size == p.CMD_LEN else "feedback", size))
    want = p.checksum(frame[:-1])
    return "checksum   0x{:02X}  {}".format(frame[-1], "ok" if want == frame[-1] else
                                           "WRONG: the sum of the bytes before it is "
                                           "0x{:02X}".format(want))


def explain_command(frame: bytes) -> List[str]:
    """A control frame (host -> controller), field by field."""
    tail = _checksum_line(frame, p.CMD_LEN)
    c = p.unpack_command(frame)
    length_ok = frame[2] == p.CMD_LENGTH_BYTE
    return ["control frame (host -> controller): " + p.hexdump(frame),
            "length     0x{:02X}  {}".format(frame[2], "ok" if length_ok else
                                             "expected 0x{:02X}".format(p.CMD_LENGTH_BYTE)),
            "control    0x{:02X}  front bumper sensor {}, rear {}".format(
                c.control, "enabled" if c.front_bumper_enabled else "disabled",
                "enabled" if c.rear_bumper_enabled else "disabled"),
            "motors     0x{:02X}  left {}, right {}".format(
                frame[4], STATES[c.left_state], STATES[c.right_state]),
            "L_Speed    {:+d} RPM".format(c.left_rpm),
            "R_Speed    {:+d} RPM".format(c.right_rpm),
            tail]


def battery_text(fb: p.Feedback) -> str:
    """``87 %  39.2 V  -1.50 A (discharging)  12 cycles``."""
    flow = ("charging" if fb.current_raw > 0 else "discharging" if fb.current_raw < 0
            else "idle")
    return "{} %  {:.1f} V  {:+.2f} A ({})  {} cycles".format(
        fb.soc, fb.voltage, fb.current, flow, fb.cycles)


def explain_feedback(frame: bytes) -> List[str]:
    """A feedback frame (controller -> host), field by field."""
    tail = _checksum_line(frame, p.FEEDBACK_LEN)
    fb = p.unpack_feedback(frame)
    lost = fb.lost_wheels
    return ["feedback frame (controller -> host): " + p.hexdump(frame),
            "length     0x{:02X}  {}".format(fb.length_byte, "ok" if fb.length_byte in
                                             p.FEEDBACK_LENGTH_BYTES else "NOT ACCEPTED"),
            "encoders   {} (mm of wheel travel, wrap at 2^32)".format(" ".join(
                "{} {}".format(n, e) for n, e in zip(chassis.WHEELS, fb.encoders))),
            "battery    " + battery_text(fb),
            "bumpers    front {} rear {}".format("TRIGGERED" if fb.front_bumper else "clear",
                                                "TRIGGERED" if fb.rear_bumper else "clear"),
            "drivers    {}".format("lost: " + ", ".join(lost) if lost else "all answer"),
            "RC         {}".format("has control" if fb.rc_active else "idle"),
            "BMS        {}  sensor 1 {}".format("LOST" if fb.bms_lost else "ok",
                                              "LOST" if fb.sensor_lost else "ok"),
            "climate    {} degC  {} % RH".format(fb.temperature, fb.humidity),
            tail]
