"""The MCtrlNode ROS node: a drop-in replacement for the vendor's FourDriver driver.

``rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]``. Subscribes
``CtrlCmd`` (dgvmsg/DriverVelocity: add 100 = left side, 101 = right side, VRPM = motor
RPM) and publishes ``DriverEncounterS`` (dgvmsg/EncounterV) for every feedback frame,
as the vendor's node does; beyond it, ``cmd_vel``, odometry, battery, bumpers and
diagnostics in standard messages. The serial work lives in ``link``, the timing in
``control``, the parameters in ``settings``; this module binds them to ROS.
"""
from __future__ import annotations

import logging
import math
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import rosgraph
import rospy
import serial
import yaml
from dgvmsg.msg import DriverVelocity, Encounter, EncounterV
from geometry_msgs.msg import Twist
from std_srvs.srv import Empty, EmptyResponse, SetBool, SetBoolResponse

from . import control, kinematics, protocol, settings as sett
from .link import LinkError, SerialLink, open_port
from .ros_master import MasterWatch
from .settings import USAGE, Settings, UsageError, make_settings, positional, unknown

NODE_NAME = "MCtrlNode"
ADDR_LEFT = 100
ADDR_RIGHT = 101
#: devadd of the four encoders in a feedback frame's order: LF, RF, LB, RB.
ENCODER_ADDRS = (100, 101, 102, 103)
WARN_PERIOD = 5.0


def read_private_params() -> Dict[str, Any]:
    """Every private parameter of this node, by its name below ``~``."""
    ns = rospy.get_name() + "/"
    out: Dict[str, Any] = {}
    for full in rospy.get_param_names():
        if full.startswith(ns):
            out[full[len(ns):]] = rospy.get_param(full)
    return out


class MCtrlNode:
    """Binds the link, the writer and the state publishers to ROS."""

    def __init__(self, settings: Settings, opened: Optional[serial.Serial] = None) -> None:
        from .ros_diagnostics import Diagnostics
        from .ros_state import StatePublisher
        self.settings = s = settings
        self.log = logging.getLogger("rosout.mctrl")
        geometry = kinematics.Geometry(s.wheel_diameter, s.gear_ratio, s.wheel_separation,
                                       s.wheel_separation_multiplier, s.mm_per_count)
        self.drive = control.Drive(
            left_dir=s.left_dir, right_dir=s.right_dir, max_rpm=s.max_rpm,
            cmd_timeout=s.cmd_timeout, front_bumper=s.front_bumper, rear_bumper=s.rear_bumper,
            geometry=geometry, idle_mode=s.idle_mode,
            limits=kinematics.Limits(s.max_linear_velocity, s.max_angular_velocity,
                                     s.max_linear_acceleration, s.max_angular_acceleration))
        self.link = SerialLink(s.port, s.baud, on_frame=self._on_frame,
                               on_connection=self._on_connection,
                               parser=protocol.FeedbackParser(s.feedback_length_bytes),
                               logger=logging.getLogger("rosout.mctrl_link"))
        if opened is not None:
            if opened.port == s.port and opened.baudrate == s.baud:
                self.link.adopt(opened)
            else:
                opened.close()
        self.writer = control.Writer(self.drive, self.link.write,
                                     lambda: self.link.connected_since, rate=s.rate,
                                     min_gap=protocol.frame_time(protocol.CMD_LEN, s.baud))
        self.odometry = kinematics.Odometry(geometry, left_dir=s.left_dir,
                                            right_dir=s.right_dir, max_rpm=self.drive.max_rpm)
        self.feedback: Optional[protocol.Feedback] = None
        self._seq = 0
        self._shut = False
        self._pub = rospy.Publisher("DriverEncounterS", EncounterV, queue_size=50)
        self.state = StatePublisher(s, self.odometry)
        self.diagnostics = Diagnostics(s, self.link, self.drive, self.odometry,
                                       lambda: self.feedback)
        self._subs: List[rospy.Subscriber] = []
        self._services: List[rospy.Service] = []
        self.master_watch = MasterWatch()

    def start(self) -> None:
        s = self.settings
        if s.cmd_timeout <= 0:
            rospy.logwarn("~cmd_timeout is 0: the command timeout is OFF; the robot keeps "
                          "the last command until told otherwise (the controller's own "
                          "500 ms watchdog still needs our keepalive to stay quiet)")
        if s.rate < 2.0:
            rospy.logwarn("~rate %.2f Hz is below 2 Hz: the controller stops the chassis "
                          "after 500 ms without a frame", s.rate)
        if s.max_rpm > protocol.RPM_MAX:
            rospy.logwarn("~max_rpm %d is above the protocol limit; using %d",
                          s.max_rpm, protocol.RPM_MAX)
        rospy.on_shutdown(self.shutdown)
        self.link.start()
        self.writer.start()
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
        rospy.loginfo("MCtrlNode: %s at %d baud, directions left %+d right %+d, "
                      "keepalive %.1f Hz, command timeout %.2f s", s.port, s.baud,
                      s.left_dir, s.right_dir, s.rate, s.cmd_timeout)

    # --- ROS -> wire -------------------------------------------------------------------
    def _on_cmd(self, msg: DriverVelocity) -> None:
        now = time.monotonic()
        left = right = None
        unknown_addrs = []
        for d in msg.driver:
            if d.add == ADDR_LEFT:
                left = d.VRPM
            elif d.add == ADDR_RIGHT:
                right = d.VRPM
            else:
                unknown_addrs.append(d.add)
        if unknown_addrs:
            rospy.logwarn_throttle(WARN_PERIOD, "CtrlCmd: ignoring address(es) {} (only 100 = "
                                   "left and 101 = right are used)".format(unknown_addrs[:5]))
        if left is None and right is None:
            return
        limit = self.drive.max_rpm
        if (left is not None and abs(left) > limit) or (right is not None and abs(right) > limit):
            rospy.logwarn_throttle(WARN_PERIOD, "CtrlCmd: VRPM beyond +-{} clamped".format(limit))
        if self.drive.update(left, right, now):
            self.writer.poke()
        else:
            rospy.logwarn_throttle(WARN_PERIOD, "CtrlCmd ignored: motors are disabled "
                                   "(call ~set_motors_enabled true)")

    def _on_cmd_vel(self, msg: Twist) -> None:
        now = time.monotonic()
        v, w = msg.linear.x, msg.angular.z
        if not (math.isfinite(v) and math.isfinite(w)):
            rospy.logwarn_throttle(WARN_PERIOD, "cmd_vel: rejected a non-finite command "
                                   "(linear.x={}, angular.z={})".format(v, w))
            return
        if self.drive.update_velocity(v, w, now):
            self.writer.poke()
        else:
            rospy.logwarn_throttle(WARN_PERIOD, "cmd_vel ignored: motors are disabled "
                                   "(call ~set_motors_enabled true)")

    def _on_set_enabled(self, req: Any) -> SetBoolResponse:
        self.drive.set_enabled(bool(req.data), time.monotonic())
        self.writer.poke()
        text = "motors enabled" if req.data else "motors disabled: coasting, commands ignored"
        rospy.loginfo("~set_motors_enabled: %s", text)
        return SetBoolResponse(success=True, message=text)

    def _on_reset_odometry(self, _req: Any) -> EmptyResponse:
        self.state.reset_odometry()
        rospy.loginfo("~reset_odometry: pose reset to zero")
        return EmptyResponse()

    def _on_connection(self, up: bool) -> None:
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command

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
        self._warn_on_change(prev, fb)

    def _encounters(self, fb: protocol.Feedback, stamp: rospy.Time) -> EncounterV:
        out = EncounterV()
        frame_id = self.settings.frame_id
        for addr, count, down in zip(ENCODER_ADDRS, fb.encoders, fb.driver_lost):
            e = Encounter()
            e.header.seq = self._seq
            e.header.stamp = stamp
            e.header.frame_id = frame_id
            e.devadd = addr
            e.now = stamp
            e.encounter = count
            e.DrivStatus = 1 if down else 0
            out.cnt.append(e)
        return out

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
        self.diagnostics.stop()
        self.master_watch.stop()
        for sub in self._subs:
            sub.unregister()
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


def early_port(full_argv: Sequence[str], args: Dict[str, Any]) -> Tuple[str, int]:
    """The port and baud this node will use, found before it registers with the master:
    positional argument, then ``_port:=`` on the command line, then ~port on the
    parameter server, then the default (the same order init_node and make_settings use)."""
    private: Dict[str, Any] = {}
    for a in full_argv[1:]:
        if a.startswith("_") and not a.startswith("__") and ":=" in a:
            key, value = a[1:].split(":=", 1)
            try:
                private[key] = yaml.safe_load(value)
            except yaml.YAMLError:
                private[key] = value
    name = rosgraph.names.load_mappings(full_argv).get("__name", NODE_NAME)
    full = rosgraph.names.ns_join(rosgraph.names.get_ros_namespace(argv=full_argv), name)
    master = rosgraph.Master(full)
    defaults = sett.defaults()

    def get(key: str) -> Any:
        if key in args:
            return args[key]
        if key in private:
            return private[key]
        try:
            if master.hasParam(full + "/" + key):
                return master.getParam(full + "/" + key)
        except (rosgraph.MasterError, OSError):
            pass
        return defaults[key]

    return sett.frame_name(get("port"), "port"), sett.baud(get("baud"), "baud")


def claim_port(full_argv: Sequence[str], args: Dict[str, Any]) -> Optional[serial.Serial]:
    """Open the port before registering: when another driver holds it, fail now, so a
    second node with the same name does not make the master shut the first one down."""
    try:
        port, baud = early_port(full_argv, args)
    except UsageError:
        return None   # reported with the other parameters after init_node
    try:
        return open_port(port, baud)
    except LinkError as err:
        if err.busy:
            raise
        return None   # missing or not permitted: the link says why and retries


def main(argv: Optional[List[str]] = None) -> int:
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
    # The GIL is handed between threads every 5 ms by default; a command waiting for the
    # writer thread should not wait that long behind the reader.
    sys.setswitchinterval(0.001)
    node = MCtrlNode(settings, opened)
    node.start()
    try:
        rospy.spin()
    finally:
        node.shutdown("exit")
    return 0
