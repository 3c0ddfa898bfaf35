"""The MCtrlNode ROS 2 node: the vendor's driver on rclpy, on the core of ``ros``.

``ros2 run MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]] [--ros-args ...]``.
The same topics, services, parameters and safety as the ROS 1 node (docs/ros2.md):
what both generations do is ``common.node``'s; this module holds what is rclpy's: the
executor on a thread of its own, signals to the main thread, declared parameters.
"""
from __future__ import annotations

import gc
import logging
import signal
import sys
import threading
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
from sensor_msgs.msg import JointState
from std_srvs.srv import Empty, SetBool

from dgvmsg.msg import DriverVelocity

from ..common import parameters, startup
from ..common.node import DriverNode
from ..common.state import StateFeed
from ..common.status import Tasks
from ..core import joints
from ..core.capture import CaptureWriter
from ..core.link import LinkError
from ..core.settings import USAGE_ROS2, Settings, UsageError, make_settings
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


class Driver(DriverNode):
    """``common.node.DriverNode`` on one rclpy node: its log, clock, topics, services
    and live parameters."""

    PRIVATE = "~/"

    def __init__(self, node: Node, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter]) -> None:
        self.node = node
        self.log = node.get_logger()
        self._clock = node.get_clock()
        self.stamped = bool(node.get_parameter(parameters.STAMPED_CMD_VEL).value)
        self.type_watch = CommandTypeWatch(
            node, CMD_VEL, TwistStamped if self.stamped else Twist,
            "Set {}:={}".format(parameters.STAMPED_CMD_VEL, str(not self.stamped).lower()))
        super().__init__(s, opened, capture)
        self.INACTIVE = (" not obeyed: the node is inactive, its motors braked (ros2 "
                         "lifecycle set {} activate)".format(node.get_fully_qualified_name()))
        self.live = params.LiveParameters(node, lambda: self.settings, self.apply_settings)

    def info(self, text: str) -> None:
        self.log.info(text)

    def warn(self, text: str) -> None:
        self.log.warning(text)

    def link_logger(self) -> logging.Logger:
        log = logging.getLogger("mctrl.link")
        log.setLevel(logging.INFO)
        log.propagate = False
        log.handlers = [ToRclpy(self.log)]
        return log

    def now(self) -> Any:
        return self._clock.now().to_msg()

    def make_state(self) -> StateFeed:
        return StatePublisher(self.node, self.settings, self.odometry)

    def make_diagnostics(self, tasks: Tasks) -> Callable[[], None]:
        return Diagnostics(self.node, tasks, self.now, self._on_diagnostics).publish

    def diagnostic_period(self) -> float:
        return float(self.node.get_parameter("diagnostic_period").value)

    def subscribe(self) -> None:
        n = self.node
        n.create_subscription(DriverVelocity, "CtrlCmd",
                              lambda m: self.on_ctrlcmd([(d.add, d.vrpm) for d in m.driver]),
                              qos.COMMAND)
        if self.stamped:
            n.create_subscription(TwistStamped, CMD_VEL, self._on_cmd_vel_stamped, qos.COMMAND)
        else:
            n.create_subscription(Twist, CMD_VEL,
                                  lambda m: self.on_cmd_vel(m.linear.x, m.angular.z),
                                  qos.COMMAND)
        n.create_subscription(JointState, joints.COMMAND_TOPIC,
                              lambda m: self.on_joint_commands(m.name, m.velocity),
                              qos.COMMAND)
        n.create_service(SetBool, "~/set_motors_enabled", self._on_set_enabled)
        n.create_service(Empty, "~/reset_odometry", self._on_reset_odometry)

    def after_stop(self) -> None:
        self.live.close()

    def _on_cmd_vel_stamped(self, msg: TwistStamped) -> None:
        stamp = msg.header.stamp
        age = None
        if stamp.sec or stamp.nanosec:    # a zero stamp is "now", as diff_drive_controller
            age = (self._clock.now().nanoseconds - stamp.sec * NS - stamp.nanosec) / NS
        self.on_cmd_vel(msg.twist.linear.x, msg.twist.angular.z, age)

    def _on_diagnostics(self) -> None:
        """Once per diagnostics period, on its thread: the graph checks."""
        for text in self.type_watch.check():
            self.warn(text)

    def _on_set_enabled(self, req: Any, resp: Any) -> Any:
        resp.message = self.set_motors_enabled(bool(req.data))
        resp.success = True
        return resp

    def _on_reset_odometry(self, _req: Any, resp: Any) -> Any:
        self.reset_odometry()
        return resp


def main(argv: Optional[List[str]] = None) -> int:
    startup.line_buffered()
    full = list(sys.argv if argv is None else argv)
    user, ros = parameters.split(full)
    if user[:1] in (["-h"], ["--help"]):
        print(USAGE)
        return 0
    try:
        given = startup.command_line([full[0]] + user)   # before any ROS
        early = parameters.RosArguments(ros).parameters()
        managed = is_managed(early)
    except UsageError as err:
        return startup.fail("{}. {}".format(err, USAGE), 2)
    # Signals go to the main thread's sigwait only (threads started from now on inherit
    # the mask): rclpy's executor sleeps in C, where a Python handler would not run.
    signal.pthread_sigmask(signal.SIG_BLOCK, EXIT_SIGNALS)
    try:
        opened = None if managed else claim(dict(early, **given))   # managed: on configure
    except LinkError as err:
        return startup.fail(startup.BUSY.format(err), 1)
    try:
        rclpy.init(args=full, signal_handler_options=SignalHandlerOptions.NO)
    except (_rclpy.RCLError, _rclpy.UnknownROSArgsError) as err:
        if opened is not None:
            opened.close()
        reason = str(err).split(", at /")[0].rstrip(".")   # rcl's source line is no help
        return startup.fail("bad ROS arguments: {}. {}".format(reason, USAGE), 2)
    try:
        return run_managed(given, early) if managed else run(given, early, opened)
    finally:
        if rclpy.ok():
            rclpy.shutdown()


def is_managed(early: dict) -> bool:
    """The ``managed`` parameter as given at start (read-only: it decides the node's kind)."""
    value = early.get(parameters.MANAGED, False)
    if not isinstance(value, bool):
        raise UsageError("parameter {} must be true or false, got {!r}".format(
            parameters.MANAGED, value))
    return value


def claim(values: dict) -> Optional[serial.Serial]:
    """The port the parameters name, claimed before the node exists."""
    try:
        s = make_settings(values, {})
    except UsageError:
        return None   # reported with the declared parameters
    return startup.claim(s.port, s.baud)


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
    node = rclpy.create_node(parameters.NODE_NAME, parameter_overrides=overrides(given))
    log = node.get_logger()
    try:
        settings = make_settings(params.declare(node), given)
    except UsageError as err:
        return startup.bad_settings(err, USAGE, opened, log.fatal)
    spinner = Spinner(node)

    def make(s: Settings, port: Optional[serial.Serial],
             capture: Optional[CaptureWriter]) -> Driver:
        driver = Driver(node, s, port, capture)
        warn_undeclared(node, early)
        return driver

    def wait(_driver: DriverNode) -> None:
        spinner.start()
        freeze()
        signal.sigwait(EXIT_SIGNALS)

    try:
        return startup.serve(settings, opened, make, wait, log.info, log.fatal)
    except (InvalidQosOverridesError, InvalidParameterTypeException) as err:
        return startup.fail("bad QoS override: {}. {}".format(err, USAGE), 2)
    finally:
        spinner.stop()
        node.destroy_node()


def run_managed(given: dict, early: dict) -> int:
    """The lifecycle node: unconfigured until told, each transition ``lifecycle.Chassis``'s;
    a signal in any state ends it with the stop frame last."""
    from rclpy.lifecycle import LifecycleNode

    from . import lifecycle
    node = LifecycleNode(parameters.NODE_NAME, parameter_overrides=overrides(given))
    log = node.get_logger()
    try:
        params.declare(node)
        refused = ""
    except UsageError as err:      # the node still comes up: configure says why it fails
        refused = str(err)
        log.error("{}: configure will fail until the node is started with it fixed"
                  .format(refused))

    def make() -> Driver:
        if refused:
            raise startup.Refused(refused, 2)
        try:
            s = make_settings(params.values(node), given)
        except UsageError as err:
            raise startup.Refused(str(err), 2) from err
        opened = startup.claim_or_refuse(s.port, s.baud)
        capture = startup.capture_for(s, opened, log.info)
        try:
            driver = Driver(node, s, opened, capture)
        except (InvalidQosOverridesError, InvalidParameterTypeException) as err:
            raise startup.Refused("bad QoS override: {}".format(err), 2) from err
        warn_undeclared(node, early)
        return driver

    chassis = lifecycle.Chassis(node, make)
    node.add_managed_entity(chassis)
    sys.setswitchinterval(startup.SWITCH_INTERVAL)
    spinner = Spinner(node)
    log.info("managed node: unconfigured, the port closed (ros2 lifecycle set {} "
             "configure)".format(node.get_fully_qualified_name()))
    try:
        spinner.start()
        freeze()
        signal.sigwait(EXIT_SIGNALS)
    finally:
        chassis.end()              # the stop frame first, whatever the state
        spinner.stop()
        finalize(node)
        node.destroy_node()
    return 0


def finalize(node: Any) -> None:
    """Tell the graph the node is finalized, as rclcpp's lifecycle node does on exit."""
    try:
        node.trigger_shutdown()
    except (_rclpy.RCLError, RuntimeError):
        pass                       # finalized already


def freeze() -> None:
    """A full collection walks rclpy's and the messages' objects holding the GIL, long
    enough to stretch a keepalive gap (docs/performance.md, "Measured choices")."""
    gc.freeze()


def overrides(given: dict) -> List[rclpy.parameter.Parameter]:
    """The positional arguments as parameter values of their declared types."""
    s = make_settings({}, given)
    return [rclpy.parameter.Parameter(k, value=getattr(s, k)) for k in given]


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
