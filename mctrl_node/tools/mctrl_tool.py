"""``mctrl-tool``: the Linux replacement for the vendor's Windows serial test tool.

No ROS needed. ``monitor`` shows the decoded feedback live, ``drive`` sends a speed every
100 ms and stops at the end or on Ctrl-C, ``stop`` sends one stop frame, ``decode``
explains a frame field by field, ``encode`` prints a control frame, and ``plot`` draws
a recorded bag (path, wheel speeds, battery) into one PNG; ``urdf`` prints the chassis
model from a parameter file (or checks a URDF against one), ``controllers`` the
ros2_control controllers' parameter file; ``commission`` (on blocks) and ``calibrate``
(on the floor) measure what the manual leaves open (docs/commissioning.md).
"""
from __future__ import annotations

import argparse
import signal
import sys
import threading
import time
from types import ModuleType
from typing import Callable, List, Optional, TextIO

from ..common.parameters import assignment
from ..core import chassis, motion
from ..core import protocol as p
from ..core.link import LinkError, SerialLink, Tap
from ..core.settings import NODE_NAME, Settings
from .explain import FrameError, explain, is_bad, lost_drivers

#: How often ``drive`` repeats its frame: the keepalive the manual recommends, s.
DRIVE_PERIOD = 1.0 / chassis.KEEPALIVE_RATE
#: Silence longer than the node's default feedback_timeout: the controller is silent.
FEEDBACK_TIMEOUT = Settings().feedback_timeout


class ToolError(Exception):
    """A user mistake or an unusable port: printed as one line, exit status 1."""


# --- decode / encode -----------------------------------------------------------------
def parse_hex(words: List[str]) -> bytes:
    text = "".join(words).replace(" ", "").replace(",", "").replace("0x", "")
    try:
        return bytes.fromhex(text)
    except ValueError:
        raise ToolError("not hex: {!r} (give bytes like 66 AA 0B ...)".format(" ".join(words))) \
            from None


# --- port commands -------------------------------------------------------------------
class LatestFeedback:
    """The latest feedback frame and the frame rate, filled by the link's reader thread."""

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

    def age(self) -> float:
        """Seconds since the latest frame (inf before the first)."""
        times = self._times
        return time.monotonic() - times[-1] if times else float("inf")


def open_link(port: str, baud: int, feed: LatestFeedback,
              tap: Optional[Tap] = None) -> SerialLink:
    """The port opened now (ToolError with the reason if it cannot be), not yet read."""
    link = SerialLink(port, baud, on_frame=feed, tap=tap)
    try:
        link.open_once()
    except LinkError as err:
        raise ToolError(str(err)) from None
    return link


def motion_reasons(feed: LatestFeedback, link: SerialLink) -> str:
    """Why the chassis will not move, as far as the feedback tells (the tool commands
    nothing): ``can move`` or the reason keys."""
    heard = feed.age() <= FEEDBACK_TIMEOUT
    state = motion.assess(motion.from_feedback(feed.last, link.connected, heard), {})
    return "motion: " + (" ".join(state.reasons) or "can move")


def _status_line(feed: LatestFeedback, link: SerialLink) -> str:
    fb, st = feed.last, link.parser.stats
    if fb is None:
        head = "no feedback yet"
    else:
        head = ("enc {} | bat {}% {:.1f}V {:+.2f}A | bump {}{} | rc {} | lost {} | "
                "{}C {}%").format(" ".join(map(str, fb.encoders)), fb.soc, fb.voltage, fb.current,
                                  "F" if fb.front_bumper else "-", "R" if fb.rear_bumper else "-",
                                  "ON" if fb.rc_active else "off",
                                  " ".join(lost_drivers(fb)) or "none",
                                  fb.temperature, fb.humidity)
    return "{} | {:.0f} fr/s | frames {} csum err {} len err {} skipped {} | {}".format(
        head, feed.rate(), st.frames, st.checksum_errors, st.length_errors, st.bytes_skipped,
        motion_reasons(feed, link))


class Stopper:
    """Turns Ctrl-C and SIGTERM into a flag the loops poll."""

    def __init__(self) -> None:
        self.event = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: self.event.set())


def cmd_monitor(args: argparse.Namespace, out: TextIO) -> int:
    feed = LatestFeedback()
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
    feed = LatestFeedback()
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
    link = open_link(args.port, args.baud, LatestFeedback())
    sent = link.close(final=p.stop_frame())
    print("stop frame {}: {}".format("sent" if sent else "NOT sent", p.hexdump(p.stop_frame())),
          file=out)
    return 0 if sent else 1


def cmd_decode(args: argparse.Namespace, out: TextIO) -> int:
    """Exit status 0 for a valid frame, 1 when its checksum or length byte is wrong."""
    if args.capture:
        return decode_capture_file(args.capture, out)
    if not args.hex:
        raise ToolError("decode needs a frame's bytes (decode 66 AA 0B ...) or --capture FILE")
    try:
        lines = explain(parse_hex(args.hex))
    except FrameError as err:
        raise ToolError(str(err)) from None
    for line in lines:
        print(line, file=out)
    return 1 if is_bad(lines) else 0


def decode_capture_file(path: str, out: TextIO) -> int:
    """A capture frame by frame; exit status 1 when it holds bad checksums or lengths."""
    from ..core.capture import CaptureError
    from .capture import decode_capture
    try:
        _, bad = decode_capture(path, out)
    except CaptureError as err:
        raise ToolError(str(err)) from None
    return 1 if bad else 0


def cmd_capture(args: argparse.Namespace, out: TextIO) -> int:
    """Record what the controller sends until Ctrl-C or --for."""
    from ..core.capture import CaptureWriter
    try:
        writer = CaptureWriter(args.file, port=args.port, baud=args.baud,
                               max_bytes=int(args.max_mb * 1024 * 1024))
    except OSError as err:
        raise ToolError("cannot write {}: {}".format(args.file, err.strerror or err)) from None
    feed = LatestFeedback()
    try:
        link = open_link(args.port, args.baud, feed, tap=writer.record)
    except ToolError:
        writer.close()
        raise
    stopper = Stopper()
    link.start()
    print("capturing {} to {} (the tool sends nothing); Ctrl-C stops".format(
        args.port, args.file), file=out, flush=True)
    end = None if args.seconds is None else time.monotonic() + args.seconds
    try:
        while not stopper.event.wait(0.1):
            if (end is not None and time.monotonic() >= end) or writer.capped:
                break
    finally:
        link.close()
        writer.close()
    print("captured {} feedback frames, {} bytes written{}".format(
        feed.count, writer.written, " (SIZE CAP REACHED)" if writer.capped else ""), file=out)
    return 0


def cmd_panel(args: argparse.Namespace, out: TextIO) -> int:
    """The full-screen panel; needs a terminal."""
    if not (sys.stdin.isatty() and out.isatty()):
        raise ToolError("panel needs a terminal (run it in a shell, not through a pipe)")
    from .panel import run_panel
    return run_panel(args.port, args.baud)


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


def cmd_urdf(args: argparse.Namespace, out: TextIO) -> int:
    """The model from the parameters; with --check, where a URDF disagrees with them."""
    from ..core import description
    settings = _settings(args)
    if args.check is None:
        control = namespace_of(args.node) if args.ros2_control else None
        _emit(args, out, description.urdf(settings, args.frame_prefix, control))
        return 0
    return _check_urdf(args.check, settings, out)


def cmd_controllers(args: argparse.Namespace, out: TextIO) -> int:
    """The ros2_control controllers' parameter file from the node's parameters."""
    from ..core import control
    _emit(args, out, control.controllers_yaml(_settings(args)))
    return 0


def cmd_commission(args: argparse.Namespace, out: TextIO) -> int:
    """The automatic part, wheels off the ground (docs/commissioning.md)."""
    from .commission import Commission

    def procedure(session, asker, report) -> None:
        Commission(session, asker, report, args.max_rpm, look=not args.no_look).run(args.yes)
    return measured_run(args, out, "commission", procedure)


def cmd_calibrate(args: argparse.Namespace, out: TextIO) -> int:
    """The guided part, on the floor (docs/commissioning.md)."""
    from .calibrate import Calibration, OdometryDriver
    from .session import Aborted

    def procedure(session, asker, report) -> None:
        reference = (None if args.reference is None else
                     _reference(args.reference, args.reference_side))
        driver = OdometryDriver(session, report.settings, args.speed, args.turn_rate)
        driver.start()
        steps = "drive {:g} m ahead, turn in place {:g} times".format(args.distance,
                                                                        args.turns)
        if args.umbmark:
            steps += ", and drive {} squares of {:g} m".format(2 * args.runs, args.size)
        if not args.yes and not asker.yes("The robot will {} by its odometry: is the "
                                          "space around it clear?".format(steps)):
            raise Aborted("the space is not clear: nothing moved")
        cal = Calibration(driver, asker, report, reference)
        cal.straight(args.distance)
        cal.rotate(args.turns)
        if args.umbmark:
            cal.umbmark(args.size, args.runs, args.pause)
    return measured_run(args, out, "calibrate", procedure)


def _reference(topic: str, reference: Optional[Callable[[], ModuleType]]):
    """The pose topic's reader of the ROS the environment names."""
    if reference is None:
        raise ToolError("--reference needs ROS: run scripts/mctrl-tool")
    try:
        return reference().pose_reference(topic)
    except (RuntimeError, ValueError) as err:
        raise ToolError(str(err)) from None


def measured_run(args: argparse.Namespace, out: TextIO, tool: str, procedure) -> int:
    """Settings in, the procedure on the port, the report out; the exit status. A
    ``--write`` file that cannot be written is refused before anything moves."""
    from .params_file import ParamsError, ParamsFile
    from .report import Report, print_report, write_json
    from .session import Aborted, Asker, PortRefused, Session, Signals
    try:
        report = Report(tool, _settings(args))
        if args.write:
            ParamsFile.read(args.write, args.config).where(args.node)
    except (ToolError, ParamsError) as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 2
    session = None
    try:
        with Signals():
            session = Session(args.port, args.baud)
            with session:
                procedure(session, Asker(sys.stdin, out), report)
    except (PortRefused, ToolError) as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 2
    except Aborted as err:
        sent = session is not None and session.stop_sent
        print("mctrl-tool {}: stopped: {} ({})".format(
            tool, err, "stop frame sent" if sent else "STOP FRAME NOT SENT"), file=sys.stderr)
        return 3
    print_report(report, out)
    try:
        if args.json:
            write_json(args.json, report)
        if args.write and report.params:
            _write_params(args, report, tool, out)
    except OSError as err:
        print("mctrl-tool: cannot write: {}".format(err), file=sys.stderr)
        return 2
    except ParamsError as err:
        print("mctrl-tool: {}; nothing was written".format(err), file=sys.stderr)
        return 2
    return report.status


def _write_params(args: argparse.Namespace, report, tool: str, out: TextIO) -> None:
    """The measured values into ``--write``'s file, in ``--node``'s section."""
    from .params_file import ParamsFile
    doc = ParamsFile.read(args.write, args.config)
    where = doc.where(args.node)
    doc.set(args.node, report.params, tool)
    doc.check(args.node, report.params)
    doc.save()
    print("{}: {} measured value(s) written to {} of {}".format(
        tool, len(report.params), where, args.write), file=out)


def _settings(args: argparse.Namespace):
    """The settings of --config's sections for --node, with NAME:=VALUE over them."""
    from ..core.settings import UsageError, make_settings
    from .params_file import ParamsError, overrides, read_params
    try:
        params = read_params(args.config, args.node) if args.config else {}
        params.update(overrides(args.set))
        return make_settings(params, {})
    except (ParamsError, UsageError) as err:
        raise ToolError(str(err)) from None


def _emit(args: argparse.Namespace, out: TextIO, text: str) -> None:
    if args.output:
        _write(args.output, text)
    else:
        out.write(text)


def namespace_of(node: str) -> str:
    """``/robot1`` for the node ``/robot1/MCtrlNode`` (or ``robot1/MCtrlNode``)."""
    return "/" + node.strip("/").rpartition("/")[0]


def _check_urdf(path: str, settings, out: TextIO) -> int:
    from ..core import description
    try:
        with open(path, encoding="utf-8") as f:
            lines = description.disagreements(f.read(), settings)
    except OSError as err:
        raise ToolError("cannot read {}: {}".format(path, err.strerror or err)) from None
    except description.ModelError as err:
        raise ToolError("{} {}".format(path, err)) from None
    for line in lines:
        print("{}: {}".format(path, line), file=out)
    if not lines:
        print("{}: its wheels agree with the parameters".format(path), file=out)
    return 1 if lines else 0


def _write(path: str, text: str) -> None:
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as err:
        raise ToolError("cannot write {}: {}".format(path, err.strerror or err)) from None


def _above_zero(kind: type):
    """An argparse type: a number of ``kind`` > 0 (argparse says so and exits 2)."""
    def check(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError("not a number: {!r}".format(text)) from None
        if not value > 0:
            raise argparse.ArgumentTypeError("must be > 0, got {!r}".format(text))
        return value
    return check


def _rpm(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("RPM must be a whole number, got {!r}".format(text)) \
            from None


def _parameter_options(sp: argparse.ArgumentParser) -> None:
    """The options of the commands that read the node's parameters."""
    sp.add_argument("set", nargs="*", metavar="NAME:=VALUE",
                    help="a parameter over the file's, as the node's _NAME:=VALUE")
    sp.add_argument("-c", "--config", metavar="FILE",
                    help="the node's parameter file (config/mctrl.yaml or mctrl.ros2.yaml)")
    sp.add_argument("--node", default="/" + NODE_NAME, metavar="NAME",
                    help="the node's full name, whose sections of a ROS 2 file count, as "
                    "rcl matches them (%(default)s; /robot1/MCtrlNode in a namespace)")
    sp.add_argument("-o", "--output", metavar="FILE", help="write here instead of stdout")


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
    de = sub.add_parser("decode", help="explain a frame field by field, or a capture")
    de.add_argument("hex", nargs="*", help="the frame's bytes in hex, e.g. 66 AA 0B ...")
    de.add_argument("--capture", metavar="FILE",
                    help="print a capture frame by frame, flagging gaps, resyncs, bad checksums")
    de.set_defaults(fn=cmd_decode)
    pa = with_port("panel", "full-screen panel: drive with keys, watch every field")
    pa.set_defaults(fn=cmd_panel)
    ca = with_port("capture", "record the controller's traffic to a file (docs/capture.md)")
    ca.add_argument("file", help="the capture file to write")
    ca.add_argument("--for", dest="seconds", type=float, help="stop after SECONDS")
    ca.add_argument("--max-mb", type=float, default=64.0,
                    help="size cap in MiB: recording stops there (default %(default)s)")
    ca.set_defaults(fn=cmd_capture)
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
    ur = sub.add_parser("urdf", help="print the chassis model (URDF) made from the parameters",
                        description="Print the chassis model made from the node's parameters "
                        "(docs/description.md), or check a URDF's wheels against them.")
    _parameter_options(ur)
    ur.add_argument("--frame-prefix", default="", metavar="PREFIX",
                    help="before every link name but base_frame's, e.g. robot1/")
    ur.add_argument("--ros2-control", action="store_true",
                    help="with the <ros2_control> block: the node as the hardware of "
                    "diff_drive_controller (docs/ros2.md, ros2_control)")
    ur.add_argument("--check", metavar="URDF",
                    help="say where this URDF's wheels differ from the parameters (exit 1)")
    ur.set_defaults(fn=cmd_urdf)
    co = sub.add_parser("controllers", help="print the ros2_control controllers' parameter "
                        "file made from the parameters",
                        description="Print the parameter file of controller_manager, "
                        "diff_drive_controller and joint_state_broadcaster made from the "
                        "node's parameters (config/diff_drive.ros2.yaml is the defaults').")
    _parameter_options(co)
    co.set_defaults(fn=cmd_controllers)
    _measuring(sub)
    return ap


def _measuring(sub) -> None:
    """``commission`` and ``calibrate``: the port, the node's parameters, the outputs."""
    def parser(name: str, help_: str) -> argparse.ArgumentParser:
        sp = sub.add_parser(name, help=help_, description=help_ + " (docs/commissioning.md). "
                            "Exit 0: all agrees with the settings; 1: something differs; "
                            "2: a usage error or an unusable port; 3: stopped (stop frame "
                            "sent).")
        sp.add_argument("port", help="serial port, e.g. /dev/ttyUSB0")
        sp.add_argument("--baud", type=int, default=p.BAUD_DEFAULT, help="default %(default)s")
        sp.add_argument("set", nargs="*", metavar="NAME:=VALUE",
                        help="a parameter over the file's, as the node's _NAME:=VALUE")
        sp.add_argument("-c", "--config", metavar="FILE",
                        help="the node's parameter file (config/mctrl.yaml or mctrl.ros2.yaml)")
        sp.add_argument("--node", default="/" + NODE_NAME, metavar="NAME",
                        help="the node's full name in a ROS 2 file (%(default)s)")
        sp.add_argument("--json", metavar="FILE", help="write params, measured and problems")
        sp.add_argument("--write", metavar="FILE", help="set the measured values in this "
                        "parameter file (made from --config when it does not exist)")
        sp.add_argument("--yes", action="store_true", help="do not ask before moving")
        return sp

    cm = parser("commission", "measure a new chassis on blocks, wheels off the ground")
    cm.add_argument("--max-rpm", type=_above_zero(int), default=300,
                    help="the fastest motor RPM any move uses (default %(default)s)")
    cm.add_argument("--no-look", action="store_true", help="do not ask which side turns "
                    "(left_dir, right_dir and swap_sides are then not measured)")
    cm.set_defaults(fn=cmd_commission)
    ca = parser("calibrate", "calibrate the odometry on the floor, in clear space")
    real, count = _above_zero(float), _above_zero(int)
    ca.add_argument("--distance", type=real, default=2.0, help="straight run, m (%(default)s)")
    ca.add_argument("--turns", type=real, default=3.0, help="turns in place (%(default)s)")
    ca.add_argument("--umbmark", action="store_true", help="also drive UMBmark squares")
    ca.add_argument("--runs", type=count, default=5, help="squares each way (%(default)s)")
    ca.add_argument("--size", type=real, default=4.0, help="the square's side, m (%(default)s)")
    ca.add_argument("--pause", type=float, default=5.0, help="s between squares, to put the "
                    "robot back on its mark (%(default)s)")
    ca.add_argument("--speed", type=real, default=0.3, help="m/s (%(default)s)")
    ca.add_argument("--turn-rate", type=real, default=0.6, help="rad/s (%(default)s)")
    ca.add_argument("--reference", metavar="TOPIC", help="a pose topic (nav_msgs/Odometry or "
                    "geometry_msgs/PoseStamped) instead of a person's answers")
    ca.set_defaults(fn=cmd_calibrate)


def parse_args(argv: Optional[List[str]]) -> argparse.Namespace:
    """The command line; ``NAME:=VALUE`` may stand anywhere after the subcommand, as
    rosrun takes ``_NAME:=VALUE`` (argparse alone stops taking positionals at an
    option)."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    words = [w for w in extra if assignment(w) is not None]
    if hasattr(args, "set") and len(words) == len(extra):
        args.set += words
    elif extra:
        parser.parse_args(argv)         # argparse's own words for what it does not know
    return args


def main(argv: Optional[List[str]] = None,
         reference: Optional[Callable[[], ModuleType]] = None) -> int:
    """``reference``: the loader of a ROS generation's ``reference`` module, for
    ``calibrate --reference`` (handed in by scripts/mctrl-tool)."""
    args = parse_args(argv)
    args.reference_side = reference
    try:
        return int(args.fn(args, sys.stdout))
    except ToolError as err:
        print("mctrl-tool: {}".format(err), file=sys.stderr)
        return 1
