"""The MCtrlNode ROS node: a drop-in replacement for the vendor's FourDriver driver.

``rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]``. Subscribes
``CtrlCmd`` (dgvmsg/DriverVelocity: add 100 = left side, 101 = right side, VRPM = motor
RPM) and publishes ``DriverEncounterS`` (dgvmsg/EncounterV) for every feedback frame.
The serial work lives in ``link``, the timing in ``control``; this module only binds
them to ROS.
"""
from __future__ import annotations

import logging
import sys
import time
from typing import Any, Dict, List, NamedTuple, Optional, Sequence

import rosgraph
import rospy
from dgvmsg.msg import DriverVelocity, Encounter, EncounterV

from . import control, protocol
from .link import SerialLink

NODE_NAME = "MCtrlNode"
USAGE = ("usage: rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]"
         "  (defaults: /dev/ttyUSB0 115200 1 1; DIR: 1 = as commanded, -1 or 0 = inverted)")
ADDR_LEFT = 100
ADDR_RIGHT = 101
#: devadd of the four encoders in a feedback frame's order: LF, RF, LB, RB.
ENCODER_ADDRS = (100, 101, 102, 103)
WARN_PERIOD = 5.0

DEFAULTS: Dict[str, Any] = {
    "port": "/dev/ttyUSB0",
    "baud": protocol.BAUD_DEFAULT,
    "left_dir": 1,
    "right_dir": 1,
    "rate": 10.0,
    "cmd_timeout": 0.5,
    "max_rpm": protocol.RPM_MAX,
    "front_bumper": True,
    "rear_bumper": True,
    "frame_id": "base_link",
    "feedback_length_bytes": sorted(protocol.FEEDBACK_LENGTH_BYTES),
}


class UsageError(Exception):
    """A bad command line or parameter: one line for the user, exit status 2."""


class Settings(NamedTuple):
    port: str
    baud: int
    left_dir: int
    right_dir: int
    rate: float
    cmd_timeout: float
    max_rpm: int
    front_bumper: bool
    rear_bumper: bool
    frame_id: str
    feedback_length_bytes: List[int]


def parse_direction(value: Any, name: str) -> int:
    """``1`` = as commanded; ``-1`` or ``0`` = inverted (the vendor's two-valued flag)."""
    text = str(value).strip()
    if isinstance(value, bool) or text not in ("1", "-1", "0", "+1"):
        raise UsageError("{} must be 1 (as commanded) or -1/0 (inverted), got {!r}"
                         .format(name, value))
    return 1 if int(text) == 1 else -1


def parse_baud(value: Any) -> int:
    try:
        baud = int(str(value).strip())
    except ValueError:
        raise UsageError("BAUD must be a number such as 115200, got {!r}".format(value)) from None
    if baud <= 0:
        raise UsageError("BAUD must be positive, got {!r}".format(value))
    return baud


def positional(argv: Sequence[str]) -> Dict[str, Any]:
    """The vendor's positional arguments (after rospy.myargv) as parameter overrides."""
    args = list(argv[1:])
    if len(args) > 4:
        raise UsageError("too many arguments: {}".format(" ".join(args)))
    for a in args:
        if a.startswith("-") and a not in ("-1", "-0"):
            raise UsageError("unknown option {!r}".format(a))
    names = ("port", "baud", "left_dir", "right_dir")
    return dict(zip(names, args))


def _number(value: Any, name: str, *, minimum: float = 0.0, integer: bool = False) -> Any:
    try:
        num = int(value) if integer else float(value)
    except (TypeError, ValueError):
        raise UsageError("~{} must be a number, got {!r}".format(name, value)) from None
    if isinstance(value, bool) or num < minimum:
        raise UsageError("~{} must be a number >= {}, got {!r}".format(name, minimum, value))
    return num


def _flag(value: Any, name: str) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in ("true", "1", "yes", "on"):
        return True
    if text in ("false", "0", "no", "off"):
        return False
    raise UsageError("~{} must be true or false, got {!r}".format(name, value))


def make_settings(params: Dict[str, Any], args: Dict[str, Any]) -> Settings:
    """Merge defaults, private parameters and positional arguments (which win)."""
    merged = dict(DEFAULTS)
    merged.update({k: v for k, v in params.items() if k in DEFAULTS})
    merged.update(args)
    lengths = merged["feedback_length_bytes"]
    if not isinstance(lengths, (list, tuple)) or not all(
            isinstance(v, int) and 0 <= v <= 255 for v in lengths):
        raise UsageError("~feedback_length_bytes must be a list of byte values, got {!r}"
                         .format(lengths))
    rate = _number(merged["rate"], "rate")
    if rate <= 0:
        raise UsageError("~rate must be > 0 Hz, got {!r}".format(merged["rate"]))
    return Settings(
        port=str(merged["port"]),
        baud=parse_baud(merged["baud"]),
        left_dir=parse_direction(merged["left_dir"], "LEFT_DIR"),
        right_dir=parse_direction(merged["right_dir"], "RIGHT_DIR"),
        rate=rate,
        cmd_timeout=_number(merged["cmd_timeout"], "cmd_timeout"),
        max_rpm=_number(merged["max_rpm"], "max_rpm", integer=True),
        front_bumper=_flag(merged["front_bumper"], "front_bumper"),
        rear_bumper=_flag(merged["rear_bumper"], "rear_bumper"),
        frame_id=str(merged["frame_id"]),
        feedback_length_bytes=list(lengths),
    )


def read_private_params() -> Dict[str, Any]:
    """Every private parameter of this node, by its short name."""
    ns = rospy.get_name() + "/"
    out: Dict[str, Any] = {}
    for full in rospy.get_param_names():
        if full.startswith(ns) and "/" not in full[len(ns):]:
            out[full[len(ns):]] = rospy.get_param(full)
    return out


class MCtrlNode:
    """Binds the link and the writer to the vendor's topics."""

    def __init__(self, settings: Settings) -> None:
        self.settings = s = settings
        self.log = logging.getLogger("rosout.mctrl")
        if s.max_rpm > protocol.RPM_MAX:
            rospy.logwarn("~max_rpm %d is above the protocol limit; using %d",
                          s.max_rpm, protocol.RPM_MAX)
        self.drive = control.Drive(left_dir=s.left_dir, right_dir=s.right_dir,
                                   max_rpm=s.max_rpm, cmd_timeout=s.cmd_timeout,
                                   front_bumper=s.front_bumper, rear_bumper=s.rear_bumper)
        self.link = SerialLink(s.port, s.baud, on_frame=self._on_frame,
                               on_connection=self._on_connection,
                               parser=protocol.FeedbackParser(s.feedback_length_bytes),
                               logger=logging.getLogger("rosout.mctrl_link"))
        self.writer = control.Writer(self.drive, self.link.write,
                                     lambda: self.link.connected_since, rate=s.rate,
                                     min_gap=protocol.frame_time(protocol.CMD_LEN, s.baud))
        self.feedback: Optional[protocol.Feedback] = None
        self._seq = 0
        self._shut = False
        self._pub = rospy.Publisher("DriverEncounterS", EncounterV, queue_size=10)
        self._sub: Optional[rospy.Subscriber] = None

    def start(self) -> None:
        s = self.settings
        if s.cmd_timeout <= 0:
            rospy.logwarn("~cmd_timeout is 0: the command timeout is OFF; the robot keeps "
                          "the last command until told otherwise (the controller's own "
                          "500 ms watchdog still needs our keepalive to stay quiet)")
        if s.rate < 2.0:
            rospy.logwarn("~rate %.2f Hz is below 2 Hz: the controller stops the chassis "
                          "after 500 ms without a frame", s.rate)
        rospy.on_shutdown(self.shutdown)
        self.link.start()
        self.writer.start()
        self._sub = rospy.Subscriber("CtrlCmd", DriverVelocity, self._on_cmd, queue_size=1,
                                     tcp_nodelay=True)
        rospy.loginfo("MCtrlNode: %s at %d baud, directions left %+d right %+d, "
                      "keepalive %.1f Hz, command timeout %.2f s", s.port, s.baud,
                      s.left_dir, s.right_dir, s.rate, s.cmd_timeout)

    # --- ROS -> wire -------------------------------------------------------------------
    def _on_cmd(self, msg: DriverVelocity) -> None:
        now = time.monotonic()
        left = right = None
        unknown = []
        for d in msg.driver:
            if d.add == ADDR_LEFT:
                left = d.VRPM
            elif d.add == ADDR_RIGHT:
                right = d.VRPM
            else:
                unknown.append(d.add)
        if unknown:
            rospy.logwarn_throttle(WARN_PERIOD, "CtrlCmd: ignoring address(es) {} (only 100 = "
                                   "left and 101 = right are used)".format(unknown[:5]))
        if left is None and right is None:
            return
        limit = self.drive.max_rpm
        if (left is not None and abs(left) > limit) or (right is not None and abs(right) > limit):
            rospy.logwarn_throttle(WARN_PERIOD, "CtrlCmd: VRPM beyond +-{} clamped".format(limit))
        self.drive.update(left, right, now)
        self.writer.poke()

    def _on_connection(self, up: bool) -> None:
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command

    # --- wire -> ROS -------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, _t: float) -> None:
        stamp = rospy.Time.now()
        prev = self.feedback
        self.feedback = fb
        self._seq += 1
        out = EncounterV()
        lost = fb.driver_lost
        for addr, count, down in zip(ENCODER_ADDRS, fb.encoders, lost):
            e = Encounter()
            e.header.seq = self._seq
            e.header.stamp = stamp
            e.header.frame_id = self.settings.frame_id
            e.devadd = addr
            e.now = stamp
            e.encounter = count
            e.DrivStatus = 1 if down else 0
            out.cnt.append(e)
        try:
            self._pub.publish(out)
        except rospy.ROSException:
            return  # shutting down
        self._warn_on_change(prev, fb)

    def _warn_on_change(self, prev: Optional[protocol.Feedback], fb: protocol.Feedback) -> None:
        if prev is not None and prev.comm1 == fb.comm1:
            return
        if fb.rc_active and (prev is None or not prev.rc_active):
            rospy.logwarn_throttle(WARN_PERIOD, "the RC transmitter has taken control of the "
                                   "chassis: ROS commands are overridden")
        lost = [name for name, down in zip(("LF", "RF", "LB", "RB"), fb.driver_lost) if down]
        if lost:
            rospy.logwarn_throttle(WARN_PERIOD, "motor driver(s) {} lost communication"
                                   .format(", ".join(lost)))

    # --- exit --------------------------------------------------------------------------
    def shutdown(self, reason: str = "") -> None:
        """Write a stop frame and flush it; no thread writes after it."""
        if self._shut:
            return
        self._shut = True
        sent = self.link.close(final=self.drive.stop_frame())
        self.writer.stop()
        if self._sub is not None:
            self._sub.unregister()
        if sent:
            self.log.info("stop frame sent, serial port closed")


def wait_for_master(poll: float = 1.0) -> None:
    """Block until the ROS master answers, saying once what we wait for (as roscpp does)."""
    uri = rosgraph.get_master_uri()
    if rosgraph.is_master_online(uri):
        return
    print("MCtrlNode: waiting for the ROS master at {} (is roscore running? is "
          "ROS_MASTER_URI right?)".format(uri), file=sys.stderr, flush=True)
    while not rosgraph.is_master_online(uri):
        time.sleep(poll)


def main(argv: Optional[List[str]] = None) -> int:
    argv = rospy.myargv(sys.argv if argv is None else argv)
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(USAGE)
        return 0
    try:
        args = positional(argv)
        # Check the command line before touching ROS, so a typo fails at once.
        make_settings({}, args)
    except UsageError as err:
        print("MCtrlNode: {}. {}".format(err, USAGE), file=sys.stderr)
        return 2
    try:
        wait_for_master()
        rospy.init_node(NODE_NAME)
    except KeyboardInterrupt:
        return 130
    except rospy.ROSInitException as err:
        print("MCtrlNode: cannot start the ROS node: {}".format(err), file=sys.stderr)
        return 1
    try:
        settings = make_settings(read_private_params(), args)
    except UsageError as err:
        rospy.logfatal("%s", err)
        print("MCtrlNode: {}. {}".format(err, USAGE), file=sys.stderr)
        return 2
    node = MCtrlNode(settings)
    node.start()
    try:
        rospy.spin()
    finally:
        node.shutdown("exit")
    return 0
