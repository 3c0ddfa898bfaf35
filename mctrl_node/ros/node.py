"""The MCtrlNode ROS node: a drop-in replacement for the vendor's FourDriver driver.

``rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]``. Subscribes
``CtrlCmd`` (dgvmsg/DriverVelocity) and publishes ``DriverEncounterS``
(dgvmsg/EncounterV) for every feedback frame, as the vendor's node does
(docs/vendor-interface.md); beyond it, ``cmd_vel``, odometry, battery, bumpers and
diagnostics in standard messages. The serial work lives in ``core.link``, the timing in
``core.keepalive``, the parameters in ``core.settings``; this module binds them to ROS.
"""
from __future__ import annotations

import logging
import platform
import sys
import time
from typing import Any, List, Optional

import rospy
import serial
from geometry_msgs.msg import Twist
from std_srvs.srv import Empty, EmptyResponse, SetBool, SetBoolResponse

from dgvmsg.msg import DriverVelocity, Encounter, EncounterV

from ..common import intake
from ..common.driver import DriverCore, open_capture
from ..core import chassis, protocol
from ..core.capture import CaptureWriter
from ..core.link import LinkError
from ..core.settings import USAGE, Settings, UsageError, make_settings, positional, unknown
from .master_watch import MasterWatch
from .publish import DirectPublisher
from .startup import NODE_NAME, claim_port, read_private_params, wait_for_master


class MCtrlNode:
    """Binds the link, the keepalive writer and the state publishers to ROS."""

    def __init__(self, settings: Settings, opened: Optional[serial.Serial] = None,
                 capture: Optional[CaptureWriter] = None) -> None:
        self.settings = s = settings
        self.log = logging.getLogger("rosout.mctrl")
        # Frames (stops until a command comes) go out from here on: the chassis hears
        # from us before the publishers below are set up.
        self.core = c = DriverCore(s, self._on_frame, self._on_connection, rospy.logwarn,
                                   logging.getLogger("rosout.mctrl_link"), opened, capture)
        self.drive, self.link, self.writer = c.drive, c.link, c.writer
        self.intake, self.odometry = c.intake, c.odometry
        from .diagnostics import Diagnostics  # after the first frame: the message
        from .state import StatePublisher  # modules take tens of ms to import
        self.feedback: Optional[protocol.Feedback] = None
        self._seq = 0
        self._shut = False
        self._pub = DirectPublisher("DriverEncounterS", EncounterV)
        self._encounter_msg = EncounterV(cnt=[
            Encounter(devadd=addr) for addr in chassis.WHEEL_ADDRS])
        for e in self._encounter_msg.cnt:
            e.header.frame_id = s.frame_id
        self.state = StatePublisher(s, self.odometry)
        self.diagnostics = Diagnostics(s, self.link, self.drive, self.odometry,
                                       lambda: self.feedback, self._missed)
        self._subs: List[rospy.Subscriber] = []
        self._services: List[rospy.Service] = []
        self.master_watch = MasterWatch()

    def start(self) -> None:
        for text in intake.settings_warnings(self.settings):
            rospy.logwarn(text)
        self._check_description()
        rospy.on_shutdown(self.shutdown)
        self.link.start()
        self._subs = [
            rospy.Subscriber("CtrlCmd", DriverVelocity, self._on_cmd, queue_size=1,
                             tcp_nodelay=True),
            rospy.Subscriber("cmd_vel", Twist, self._on_cmd_vel, queue_size=1,
                             tcp_nodelay=True),
        ]
        self._services = [
            rospy.Service("~set_motors_enabled", SetBool, self._on_set_enabled),
            rospy.Service("~reset_odometry", Empty, self._on_reset_odometry),
        ]
        self.diagnostics.start()
        self.master_watch.start()
        rospy.loginfo(intake.started_line(self.settings, platform.python_version()))

    def _check_description(self) -> None:
        """The robot_description robot_state_publisher here uses (the nearest one, as it
        looks it up) against the odometry's geometry."""
        key = rospy.search_param("robot_description")
        text = rospy.get_param(key, "") if key else ""
        if text:
            warning = intake.description_warning(str(text), self.settings)
            if warning:
                rospy.logwarn(warning)

    # --- ROS -> wire -------------------------------------------------------------------
    def _on_cmd(self, msg: DriverVelocity) -> None:
        warn(self.intake.ctrlcmd([(d.add, d.VRPM) for d in msg.driver], time.monotonic()))

    def _on_cmd_vel(self, msg: Twist) -> None:
        warn(self.intake.cmd_vel(msg.linear.x, msg.angular.z, time.monotonic()))

    def _on_set_enabled(self, req: Any) -> SetBoolResponse:
        text = self.intake.set_enabled(bool(req.data), time.monotonic())
        rospy.loginfo("~set_motors_enabled: %s", text)
        return SetBoolResponse(success=True, message=text)

    def _on_reset_odometry(self, _req: Any) -> EmptyResponse:
        self.state.reset_odometry()
        rospy.loginfo("~reset_odometry: pose reset to zero")
        return EmptyResponse()

    def _on_connection(self, up: bool) -> None:
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command
        self.diagnostics.poke()

    def _missed(self) -> int:
        """Messages of the per-frame topics that subscribers not reading missed."""
        return self._pub.missed + self.state.missed()

    # --- wire -> ROS -------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, t: float) -> None:
        stamp = rospy.Time.now()
        prev = self.feedback
        self.feedback = fb
        self._seq += 1
        try:
            if self._pub.get_num_connections():
                self._pub.publish(self._encounters(fb, stamp))
            self.state.on_frame(fb, t, stamp)
        except rospy.ROSException:
            return  # shutting down
        self.diagnostics.on_frame()
        warn(intake.feedback_warnings(prev, fb))

    def _encounters(self, fb: protocol.Feedback, stamp: rospy.Time) -> EncounterV:
        # One message, refilled per frame: publish() serializes it at once, and building
        # five message objects per frame was most of the cost of this topic.
        out = self._encounter_msg
        for e, count, down in zip(out.cnt, fb.encoders, fb.driver_lost):
            e.header.seq = self._seq
            e.header.stamp = stamp
            e.now = stamp
            e.encounter = count
            e.DrivStatus = 1 if down else 0
        return out

    # --- exit --------------------------------------------------------------------------
    def shutdown(self, reason: str = "") -> None:
        """Write a stop frame and flush it; no thread writes after it."""
        if self._shut:
            return
        self._shut = True
        sent = self.core.close()
        self.diagnostics.stop()
        self.master_watch.stop()
        for sub in self._subs:
            sub.unregister()
        if sent:
            self.log.info("stop frame sent, serial port closed")


_THROTTLE = intake.Throttle()


def warn(warnings: List[intake.Warning]) -> None:
    """Log each warning, at most once per WARN_PERIOD for its kind."""
    for text in _THROTTLE.due(warnings):
        rospy.logwarn(text)


def main(argv: Optional[List[str]] = None) -> int:
    # Log lines reach a pipe or a file (roslaunch, systemd, a test) as they are written.
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(line_buffering=True)
    full_argv = list(sys.argv if argv is None else argv)
    argv = rospy.myargv(full_argv)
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
        opened = claim_port(full_argv, args)
        rospy.init_node(NODE_NAME)
    except KeyboardInterrupt:
        return 130
    except LinkError as err:
        print("MCtrlNode: {}; not starting a second driver on it.".format(err), file=sys.stderr)
        return 1
    except rospy.ROSInitException as err:
        print("MCtrlNode: cannot start the ROS node: {}".format(err), file=sys.stderr)
        return 1
    return run(args, opened)


def run(args: dict, opened: Optional[serial.Serial]) -> int:
    """The registered node: check the parameters, then spin until shutdown."""
    params = read_private_params()
    try:
        settings = make_settings(params, args)
    except UsageError as err:
        rospy.logfatal("%s", err)
        print("MCtrlNode: {}. {}".format(err, USAGE), file=sys.stderr)
        if opened is not None:
            opened.close()
        return 2
    for name in unknown(params):
        rospy.logwarn("unknown parameter ~%s is ignored (a typo? see config/mctrl.yaml)", name)
    # The GIL changes hands every 5 ms by default: the keepalive writer waiting that long
    # behind another thread, beside two CPU hogs, left gaps of 120-148 ms (1 ms: <= 105 ms).
    sys.setswitchinterval(0.001)
    try:
        capture = open_capture(settings, rospy.loginfo)
    except OSError as err:
        rospy.logfatal("cannot write the capture file %s: %s", settings.capture, err)
        print("MCtrlNode: cannot write the capture file {}: {} (check ~capture)".format(
            settings.capture, err.strerror or err), file=sys.stderr)
        return 1
    node = MCtrlNode(settings, opened, capture)
    node.start()
    try:
        rospy.spin()
    finally:
        node.shutdown("exit")
    return 0
