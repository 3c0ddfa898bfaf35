"""``mctrl-tool``: the Linux replacement for the vendor's Windows serial test tool.

No ROS needed. ``monitor`` shows the decoded feedback live, ``drive`` sends a speed every
100 ms and stops at the end or on Ctrl-C, ``stop`` sends one stop frame, ``decode``
explains a frame field by field, ``encode`` prints a control frame, and ``plot`` draws
a recorded bag (path, wheel speeds, battery) into one PNG.
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
import time
from typing import List, Optional, TextIO

from . import protocol as p
from .link import LinkError, SerialLink

DRIVE_PERIOD = 0.1
STATES = {p.MOTOR_STOP: "Stop (braked)", p.MOTOR_RUN: "run", p.MOTOR_FREE: "Free (coast)",
          0b10: "undocumented (10)"}


class ToolError(Exception):
    """A user mistake or an unusable port: printed as one line, exit status 1."""


# --- decode / encode -----------------------------------------------------------------
def explain(frame: bytes) -> List[str]:
    """Field-by-field lines for one control or feedback frame."""
    if frame[:2] == p.HEAD_CMD:
        return _explain_command(frame)
    if frame[:2] == p.HEAD_FB:
        return _explain_feedback(frame)
    raise ToolError("not a frame: it starts {} (control frames start 66 AA, feedback 88 BB)"
                    .format(p.hexdump(frame[:2]) or "with nothing"))


def _check_lines(frame: bytes, size: int) -> List[str]:
    lines = []
    if len(frame) != size:
        raise ToolError("{} bytes: a {} frame has {}".format(
            len(frame), "control" if size == p.CMD_LEN else "feedback", size))
    want = p.checksum(frame[:-1])
    ok = want == frame[-1]
    lines.append("checksum   0x{:02X}  {}".format(
        frame[-1], "ok" if ok else "WRONG: the sum of the bytes before it is 0x{:02X}".format(want)))
    return lines


def _explain_command(frame: bytes) -> List[str]:
    tail = _check_lines(frame, p.CMD_LEN)
    c = p._decode_cmd(frame, 0)
    lines = ["control frame (host -> controller): " + p.hexdump(frame),
             "length     0x{:02X}  {}".format(frame[2], "ok" if frame[2] == p.CMD_LENGTH_BYTE
                                             else "expected 0x0B"),
             "control    0x{:02X}  front bumper sensor {}, rear {}".format(
                 c.control, "enabled" if c.front_bumper_enabled else "disabled",
                 "enabled" if c.rear_bumper_enabled else "disabled"),
             "motors     0x{:02X}  left {}, right {}".format(
                 frame[4], STATES[c.left_state], STATES[c.right_state]),
             "L_Speed    {:+d} RPM".format(c.left_rpm),
             "R_Speed    {:+d} RPM".format(c.right_rpm)]
    return lines + tail


def _explain_feedback(frame: bytes) -> List[str]:
    tail = _check_lines(frame, p.FEEDBACK_LEN)
    fb = p._decode_fb(frame, 0)
    lost = [n for n, d in zip(("LF", "RF", "LB", "RB"), fb.driver_lost) if d]
    return ["feedback frame (controller -> host): " + p.hexdump(frame),
            "length     0x{:02X}  {}".format(fb.length_byte, "ok" if fb.length_byte in
                                             p.FEEDBACK_LENGTH_BYTES else "NOT ACCEPTED"),
            "encoders   LF {} RF {} LB {} RB {} (mm of wheel travel, wrap at 2^32)".format(
                *fb.encoders),
            "battery    {} %  {:.1f} V  {:+.2f} A ({})  {} cycles".format(
                fb.soc, fb.voltage, fb.current,
                "charging" if fb.current_raw > 0 else "discharging" if fb.current_raw < 0
                else "idle", fb.cycles),
            "bumpers    front {} rear {}".format("TRIGGERED" if fb.front_bumper else "clear",
                                                "TRIGGERED" if fb.rear_bumper else "clear"),
            "drivers    {}".format("lost: " + ", ".join(lost) if lost else "all answer"),
            "RC         {}".format("has control" if fb.rc_active else "idle"),
            "BMS        {}  sensor 1 {}".format("LOST" if fb.bms_lost else "ok",
                                              "LOST" if fb.sensor_lost else "ok"),
            "climate    {} degC  {} % RH".format(fb.temperature, fb.humidity)] + tail


def parse_hex(words: List[str]) -> bytes:
    text = "".join(words).replace(" ", "").replace(",", "").replace("0x", "")
    try:
        return bytes.fromhex(text)
    except ValueError:
        raise ToolError("not hex: {!r} (give bytes like 66 AA 0B ...)".format(" ".join(words))) \
            from None


# --- port commands -------------------------------------------------------------------
class Feed:
    """The latest feedback and the frame rate, filled by the link's reader thread."""

    def __init__(self) -> None:
        self.last: Optional[p.Feedback] = None
        self.count = 0
        self._times: List[float] = []
        self.event = threading.Event()

    def __call__(self, fb: p.Feedback, t: float) -> None:
        self.last = fb
        self.count += 1
        self._times = [x for x in self._times if t - x <= 1.0] + [t]
        self.event.set()

    def rate(self) -> float:
        now = time.monotonic()
        return float(len([x for x in self._times if now - x <= 1.0]))


def open_link(port: str, baud: int, feed: Feed) -> SerialLink:
    link = SerialLink(port, baud, on_frame=feed)
    try:
        link.open_once()
    except LinkError as err:
        raise ToolError(str(err)) from None
    return link


def _status_line(feed: Feed, link: SerialLink) -> str:
    fb, st = feed.last, link.parser.stats
    if fb is None:
        head = "no feedback yet"
    else:
        lost = "".join(n if d else "-" for n, d in zip(("LF ", "RF ", "LB ", "RB "),
                                                        fb.driver_lost)).strip()
        head = ("enc {} {} {} {} | bat {}% {:.1f}V {:+.2f}A | bump {}{} | rc {} | lost {} | "
                "{}C {}%").format(*fb.encoders, fb.soc, fb.voltage, fb.current,
                                  "F" if fb.front_bumper else "-", "R" if fb.rear_bumper else "-",
                                  "ON" if fb.rc_active else "off", lost or "none",
                                  fb.temperature, fb.humidity)
    return "{} | {:.0f} fr/s | frames {} csum err {} len err {} skipped {}".format(
        head, feed.rate(), st.frames, st.checksum_errors, st.length_errors, st.bytes_skipped)


class Stopper:
    """Turns Ctrl-C and SIGTERM into a flag the loops poll."""

    def __init__(self) -> None:
        self.event = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: self.event.set())


def cmd_monitor(args: argparse.Namespace, out: TextIO) -> int:
    feed = Feed()
    link = open_link(args.port, args.baud, feed)
    stopper = Stopper()
    tty = out.isatty()
    link.start()
    end = None if args.seconds is None else time.monotonic() + args.seconds
    try:
        while not stopper.event.is_set():
            if end is not None and time.monotonic() >= end:
                break
            if args.count is not None and feed.count >= args.count:
                break
            stopper.event.wait(0.25 if tty else 1.0)
            line = _status_line(feed, link)
            out.write(("\r\x1b[K" + line) if tty else line + "\n")
            out.flush()
    finally:
        link.close()
        if tty:
            out.write("\n")
    return 0 if feed.count else 1


def cmd_drive(args: argparse.Namespace, out: TextIO) -> int:
    left, right = args.rpm
    frame = p.encode_command(left, right)
    feed = Feed()
    link = open_link(args.port, args.baud, feed)
    stopper = Stopper()
    link.start()
    print("driving: left {:+d} right {:+d} RPM every {:.0f} ms{}; Ctrl-C stops".format(
        p.clamp_rpm(left), p.clamp_rpm(right), DRIVE_PERIOD * 1000,
        "" if args.seconds is None else " for {:g} s".format(args.seconds)), file=out)
    end = None if args.seconds is None else time.monotonic() + args.seconds
    next_t = time.monotonic()
    try:
        while not stopper.event.is_set() and (end is None or time.monotonic() < end):
            link.write(frame)
            next_t += DRIVE_PERIOD
            stopper.event.wait(max(0.0, next_t - time.monotonic()))
    finally:
        sent = link.close(final=p.stop_frame())
    print("stopped ({})".format("stop frame sent" if sent else "STOP FRAME NOT SENT"), file=out)
    print(_status_line(feed, link), file=out)
    return 0 if sent else 1


def cmd_stop(args: argparse.Namespace, out: TextIO) -> int:
    link = open_link(args.port, args.baud, Feed())
    sent = link.close(final=p.stop_frame())
    print("stop frame {}: {}".format("sent" if sent else "NOT sent", p.hexdump(p.stop_frame())),
          file=out)
    return 0 if sent else 1


def cmd_decode(args: argparse.Namespace, out: TextIO) -> int:
    """Exit status 0 for a valid frame, 1 when its checksum or length byte is wrong."""
    lines = explain(parse_hex(args.hex))
    for line in lines:
        print(line, file=out)
    return 1 if any("WRONG" in ln or "NOT ACCEPTED" in ln or "expected 0x0B" in ln
                    for ln in lines) else 0


def cmd_encode(args: argparse.Namespace, out: TextIO) -> int:
    left, right = args.rpm
    idle = p.MOTOR_FREE if args.free else p.MOTOR_STOP
    frame = p.encode_command(left, right, left_state=p.motor_state_for(p.clamp_rpm(left), idle),
                             right_state=p.motor_state_for(p.clamp_rpm(right), idle),
                             front_bumper=not args.no_bumpers, rear_bumper=not args.no_bumpers)
    print(p.hexdump(frame), file=out)
    return 0


def cmd_plot(args: argparse.Namespace, out: TextIO) -> int:
    from .plot import PlotError, plot_bag
    try:
        summary = plot_bag(args.bag, args.output, odom=args.odom, joints=args.joints,
                           battery=args.battery)
    except PlotError as err:
        raise ToolError(str(err)) from None
    print("wrote {} ({})".format(args.output, summary), file=out)
    return 0


def _rpm(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("RPM must be a whole number, got {!r}".format(text)) \
            from None


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="mctrl-tool", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    def with_port(name: str, help_: str) -> argparse.ArgumentParser:
        sp = sub.add_parser(name, help=help_, description=help_)
        sp.add_argument("port", help="serial port, e.g. /dev/ttyUSB0")
        sp.add_argument("--baud", type=int, default=p.BAUD_DEFAULT, help="default %(default)s")
        return sp

    m = with_port("monitor", "show decoded feedback live, with frames/s and error counts")
    m.add_argument("--for", dest="seconds", type=float, help="stop after SECONDS")
    m.add_argument("--count", type=int, help="stop after COUNT frames")
    m.set_defaults(fn=cmd_monitor)
    d = with_port("drive", "send a speed every 100 ms; stop at the end and on Ctrl-C")
    d.add_argument("--rpm", nargs=2, type=_rpm, required=True, metavar=("L", "R"),
                   help="motor RPM of the left and right side (-3500..3500)")
    d.add_argument("--for", dest="seconds", type=float, help="drive for SECONDS, then stop")
    d.set_defaults(fn=cmd_drive)
    s = with_port("stop", "send one stop frame (both sides braked)")
    s.set_defaults(fn=cmd_stop)
    de = sub.add_parser("decode", help="explain a frame field by field")
    de.add_argument("hex", nargs="+", help="the frame's bytes in hex, e.g. 66 AA 0B ...")
    de.set_defaults(fn=cmd_decode)
    en = sub.add_parser("encode", help="print the control frame for a speed")
    en.add_argument("--rpm", nargs=2, type=_rpm, required=True, metavar=("L", "R"))
    en.add_argument("--free", action="store_true", help="a side at 0 coasts instead of braking")
    en.add_argument("--no-bumpers", action="store_true", help="disable both bumper sensors")
    en.set_defaults(fn=cmd_encode)
    pl = sub.add_parser("plot", help="draw a recorded bag: path, wheel speeds, battery")
    pl.add_argument("bag", help="a ROS 1 bag with odom, joint_states and battery")
    pl.add_argument("-o", "--output", default="run.png", help="PNG to write (%(default)s)")
    pl.add_argument("--odom", default="/odom", help="odometry topic (%(default)s)")
    pl.add_argument("--joints", default="/joint_states", help="joint states topic (%(default)s)")
    pl.add_argument("--battery", default="/battery", help="battery topic (%(default)s)")
    pl.set_defaults(fn=cmd_plot)
    return ap


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.fn(args, sys.stdout))
    except ToolError as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 1
