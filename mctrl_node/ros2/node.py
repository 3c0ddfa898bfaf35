"""The MCtrlNode ROS 2 node: the vendor's driver on rclpy, on the core of ``ros``.

``ros2 run MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]] [--ros-args ...]``.
The same topics, services, parameters and safety as the ROS 1 node (docs/ros2.md):
the core's keepalive thread writes the frames, the executor only brings commands in,
and every way out writes a braked stop frame last.
"""
from __future__ import annotations

import gc
import logging
import platform
import signal
import sys
import threading
import time
from typing import Any, Callable, List, Optional

import rclpy
import rclpy.parameter
import serial
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.qos_overriding_options import InvalidQosOverridesError
from rclpy.signals import SignalHandlerOptions
from std_srvs.srv import Empty, SetBool

from dgvmsg.msg import DriverVelocity

from ..common import intake, parameters
from ..common.driver import DriverCore, open_capture
from ..common.status import Tasks
from ..core import protocol
from ..core.capture import CaptureWriter
from ..core.link import LinkError, open_port
from ..core.settings import USAGE_ROS2, Settings, UsageError, make_settings, positional
from . import params, qos
from .diagnostics import Diagnostics
from .state import StatePublisher
from .watch import CommandTypeWatch

USAGE = USAGE_ROS2
CMD_VEL = "cmd_vel"
NS = 1_000_000_000
#: What ends the node: Ctrl-C, a kill, the terminal closing; SIGUSR1 is our own "stop".
EXIT_SIGNALS = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGUSR1}


class ToRclpy(logging.Handler):
    """The core's Python log records (the link's: port lost, open again) into the node's
    rclpy logger, so they reach the console and /rosout as the node's own lines do."""

    def __init__(self, logger: Any) -> None:
        super().__init__()
        self._logger = logger

    def emit(self, record: logging.LogRecord) -> None:
        text = record.getMessage()
        if record.levelno >= logging.ERROR:
            self._logger.error(text)
        elif record.levelno >= logging.WARNING:
            self._logger.warning(text)
        elif record.levelno >= logging.INFO:
            self._logger.info(text)
        else:
            self._logger.debug(text)


def link_logger(node: Node) -> logging.Logger:
    log = logging.getLogger("mctrl.link")
    log.setLevel(logging.INFO)
    log.propagate = False
    log.handlers = [ToRclpy(node.get_logger())]
    return log


class Driver:
    """Binds the link, the keepalive writer and the state publishers to one rclpy node."""

    def __init__(self, node: Node, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter]) -> None:
        self.node = node
        self.settings = s
        self.log = node.get_logger()
        # Frames (stops until a command comes) go out from here on: the chassis hears
        # from us before the publishers below are set up.
        self.core = c = DriverCore(s, self._on_frame, self._on_connection, self.log.warning,
                                   link_logger(node), opened, capture)
        self.drive, self.link, self.writer = c.drive, c.link, c.writer
        self.intake, self.odometry = c.intake, c.odometry
        self.throttle = intake.Throttle()
        self.feedback: Optional[protocol.Feedback] = None
        self._shut = False
        self._clock = node.get_clock()
        self._poke_diagnostics: Callable[[], None] = lambda: None   # until they exist
        self.stamped = bool(node.get_parameter(parameters.STAMPED_CMD_VEL).value)
        self.type_watch = CommandTypeWatch(
            node, CMD_VEL, TwistStamped if self.stamped else Twist,
            "Set {}:={}".format(parameters.STAMPED_CMD_VEL, str(not self.stamped).lower()))
        try:
            self.state = StatePublisher(node, s, self.odometry)
            self.diagnostics = Diagnostics(
                node, Tasks(s, self.link, self.drive, self.odometry, lambda: self.feedback,
                            lambda: 0),
                float(node.get_parameter("diagnostic_period").value), self._now,
                self._on_diagnostics)
            self._poke_diagnostics = self.diagnostics.poke
        except (InvalidQosOverridesError, InvalidParameterTypeException):
            self.core.close()      # a stop frame, the port released: the node will not run
            raise
        self.live = params.LiveParameters(node, lambda: self.settings, self._apply)

    def start(self) -> None:
        for text in intake.settings_warnings(self.settings):
            self.log.warning(text)
        self.link.start()
        n = self.node
        n.create_subscription(DriverVelocity, "CtrlCmd", self._on_cmd, qos.COMMAND)
        if self.stamped:
            n.create_subscription(TwistStamped, CMD_VEL, self._on_cmd_vel_stamped, qos.COMMAND)
        else:
            n.create_subscription(Twist, CMD_VEL, self._on_cmd_vel, qos.COMMAND)
        n.create_service(SetBool, "~/set_motors_enabled", self._on_set_enabled)
        n.create_service(Empty, "~/reset_odometry", self._on_reset_odometry)
        self.diagnostics.start()
        self.log.info(intake.started_line(self.settings, platform.python_version()))

    def _now(self) -> Any:
        return self._clock.now().to_msg()

    def _warn(self, warnings: List[intake.Warning]) -> None:
        for text in self.throttle.due(warnings):
            self.log.warning(text)

    # --- ROS -> wire -------------------------------------------------------------------
    def _on_cmd(self, msg: DriverVelocity) -> None:
        self._warn(self.intake.ctrlcmd([(d.add, d.vrpm) for d in msg.driver],
                                       time.monotonic()))

    def _on_cmd_vel(self, msg: Twist) -> None:
        self._warn(self.intake.cmd_vel(msg.linear.x, msg.angular.z, time.monotonic()))

    def _on_cmd_vel_stamped(self, msg: TwistStamped) -> None:
        stamp = msg.header.stamp
        age = None
        if stamp.sec or stamp.nanosec:    # a zero stamp is "now", as diff_drive_controller
            age = (self._clock.now().nanoseconds - stamp.sec * NS - stamp.nanosec) / NS
        t = msg.twist
        self._warn(self.intake.cmd_vel(t.linear.x, t.angular.z, time.monotonic(), age))

    def _on_diagnostics(self) -> None:
        """Once per diagnostics period, on its thread: the graph checks."""
        for text in self.type_watch.check():
            self.log.warning(text)

    def _on_set_enabled(self, req: Any, resp: Any) -> Any:
        resp.message = self.intake.set_enabled(bool(req.data), time.monotonic())
        resp.success = True
        self.log.info("~/set_motors_enabled: " + resp.message)
        return resp

    def _on_reset_odometry(self, _req: Any, resp: Any) -> Any:
        self.state.reset_odometry()
        self.log.info("~/reset_odometry: pose reset to zero")
        return resp

    def _apply(self, new: Settings) -> None:
        """A live parameter changed (already checked)."""
        self.settings = new
        self.drive.set_limits(new.max_rpm, new.cmd_timeout, intake.limits_of(new))
        self.writer.poke()
        self.log.info("parameters changed: max_rpm {}, cmd_timeout {} s, cmd_vel limits "
                      "{}".format(new.max_rpm, new.cmd_timeout, intake.limits_of(new)))

    def _on_connection(self, up: bool) -> None:
        if up:
            self.writer.poke()   # first frame at once: a stop, until a fresh command
        self._poke_diagnostics()

    # --- wire -> ROS -------------------------------------------------------------------
    def _on_frame(self, fb: protocol.Feedback, t: float) -> None:
        prev = self.feedback
        self.feedback = fb
        self.state.on_frame(fb, t, self._now())
        self.diagnostics.on_frame()
        self._warn(intake.feedback_warnings(prev, fb))

    # --- exit --------------------------------------------------------------------------
    def shutdown(self) -> None:
        """Write a stop frame and flush it; no thread writes after it."""
        if self._shut:
            return
        self._shut = True
        sent = self.core.close()
        self.diagnostics.stop()
        if sent:
            self.log.info("stop frame sent, serial port closed")


def claim_port(values: dict) -> Optional[serial.Serial]:
    """Open the port before the node exists: when another driver holds it, fail now."""
    try:
        s = make_settings(values, {})
    except UsageError:
        return None   # reported with the declared parameters
    try:
        return open_port(s.port, s.baud)
    except LinkError as err:
        if err.busy:
            raise
        return None   # missing or not permitted: the link says why and retries


def fail(text: str, status: int) -> int:
    print("MCtrlNode: " + text, file=sys.stderr)
    return status


def main(argv: Optional[List[str]] = None) -> int:
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(line_buffering=True)
    full = list(sys.argv if argv is None else argv)
    user, ros = parameters.split(full)
    if user[:1] in (["-h"], ["--help"]):
        print(USAGE)
        return 0
    try:
        given = positional([full[0]] + user)
        make_settings({}, given)          # the command line first, before any ROS
        early = parameters.RosArguments(ros).parameters()
    except UsageError as err:
        return fail("{}. {}".format(err, USAGE), 2)
    # Signals go to the main thread's sigwait only (threads started from now on inherit
    # the mask): rclpy's executor sleeps in C, where a Python handler would not run.
    signal.pthread_sigmask(signal.SIG_BLOCK, EXIT_SIGNALS)
    try:
        opened = claim_port(dict(early, **given))
    except LinkError as err:
        return fail("{}; not starting a second driver on it.".format(err), 1)
    try:
        rclpy.init(args=full, signal_handler_options=SignalHandlerOptions.NO)
    except (_rclpy.RCLError, _rclpy.UnknownROSArgsError) as err:
        if opened is not None:
            opened.close()
        reason = str(err).split(", at /")[0].rstrip(".")   # rcl's source line is no help
        return fail("bad ROS arguments: {}. {}".format(reason, USAGE), 2)
    try:
        return run(given, early, opened)
    finally:
        if rclpy.ok():
            rclpy.shutdown()


def node_settings(node: Node, given: dict) -> Settings:
    values = params.declare(node)
    return make_settings(values, given)


def warn_undeclared(node: Node, early: dict) -> None:
    """Parameters given to this node that nobody declared (rclpy's own, such as
    use_sim_time, and the QoS overrides of our publishers are declared): typos."""
    log = node.get_logger()
    for name in sorted(n for n in early if not node.has_parameter(n)):
        if name.startswith(qos.OVERRIDES_PREFIX):
            log.warning("{} is not applied: only the state publishers' history, depth and "
                        "reliability may be overridden (docs/ros2.md, QoS overrides)"
                        .format(name))
        else:
            log.warning("unknown parameter {} is ignored (a typo? see "
                        "config/mctrl.ros2.yaml)".format(name))


def run(given: dict, early: dict, opened: Optional[serial.Serial]) -> int:
    """The node: declare and check the parameters, then spin until a signal."""
    node = rclpy.create_node(parameters.NODE_NAME, parameter_overrides=[
        rclpy.parameter.Parameter(k, value=v) for k, v in typed(given).items()])
    try:
        settings = node_settings(node, given)
    except UsageError as err:
        node.get_logger().fatal(str(err))
        if opened is not None:
            opened.close()
        return fail("{}. {}".format(err, USAGE), 2)
    sys.setswitchinterval(0.001)   # the keepalive writer's turn at the GIL (see ros.node)
    try:
        capture = open_capture(settings, node.get_logger().info)
    except OSError as err:
        return fail("cannot write the capture file {}: {} (check the capture parameter)"
                    .format(settings.capture, err.strerror or err), 1)
    try:
        driver = Driver(node, settings, opened, capture)
    except (InvalidQosOverridesError, InvalidParameterTypeException) as err:
        return fail("bad QoS override: {}. {}".format(err, USAGE), 2)
    warn_undeclared(node, early)
    spinner = Spinner(node)
    try:
        driver.start()
        spinner.start()
        # A full collection walks the 34k objects of rclpy and the messages (5 ms warm,
        # holding the GIL): idle keepalive gaps reached 115-126 ms; frozen, 101 ms at most.
        gc.freeze()
        signal.sigwait(EXIT_SIGNALS)
    finally:
        driver.shutdown()
        spinner.stop()
        node.destroy_node()
    return 0


def typed(given: dict) -> dict:
    """The positional arguments as parameter values of their declared types."""
    s = make_settings({}, given)
    return {k: getattr(s, k) for k in given}


class Spinner:
    """The executor on a thread of its own (owner: ``run``); when it ends by itself, it
    ends the node too."""

    def __init__(self, node: Node) -> None:
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node)
        self._stopping = False
        self._main = threading.get_ident()        # made by run(), on the main thread
        self._thread = threading.Thread(target=self._run, name="mctrl-executor", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        try:
            self.executor.spin()
        finally:
            if not self._stopping:
                signal.pthread_kill(self._main, signal.SIGUSR1)

    def stop(self, timeout: float = 5.0) -> None:
        self._stopping = True
        self.executor.shutdown(timeout_sec=timeout)
        if self._thread.is_alive():
            self._thread.join(timeout)
