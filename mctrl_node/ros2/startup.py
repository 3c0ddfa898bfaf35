"""The ROS 2 node's start-up: ``ros2 run MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR
[RIGHT_DIR]]]] [--ros-args ...]``.

One path for both kinds of node, in ``common.startup``'s order: the command line, the
port claimed, the node joining the graph and declaring its parameters, the ``Driver``
made and started, the executor on a thread of its own, signals waited for on the main
thread, the stop frame last. A managed node (``-p managed:=true``) takes the same steps;
only when they run changes: claim, make and start on configure (``lifecycle``).
"""
from __future__ import annotations

import signal
import sys
import threading
import traceback
from typing import Callable, List, Optional

import rclpy
import rclpy.parameter
import serial
from rclpy.exceptions import InvalidParameterTypeException
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.qos_overriding_options import InvalidQosOverridesError
from rclpy.signals import SignalHandlerOptions

from ..common import parameters, signals, startup
from ..core import settings
from ..core.faults import one_line
from ..core.link import LinkError
from ..core.settings import USAGE_ROS2, Settings, UsageError, make_settings
from . import params, qos
from .node import Driver

USAGE = USAGE_ROS2


def main(argv: Optional[List[str]] = None) -> int:
    startup.line_buffered()
    full = list(sys.argv if argv is None else argv)
    user, ros = parameters.split(full)
    if user[:1] in (["-h"], ["--help"]):
        print(USAGE)
        return 0
    try:
        given, typed = startup.command_line([full[0]] + user)   # before any ROS
        early = parameters.RosArguments(ros).parameters()
        managed = is_managed(early)
    except UsageError as err:
        return startup.fail("{}. {}".format(err, USAGE), 2)
    # Signals go to the main thread's sigwait only (common/signals.py): rclpy's executor
    # sleeps in C, where a Python handler would not run.
    signals.block()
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
        return serve(Maker(given, typed, early, managed), opened)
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
    defaults = settings.defaults()
    try:
        port, baud = settings.early_port(lambda name: values.get(name, defaults[name]))
    except UsageError:
        return None   # reported with the declared parameters
    return startup.claim(port, baud)


class Maker:
    """The node and its ``Driver``, from the command line: the steps both kinds take."""

    def __init__(self, given: dict, typed: Settings, early: dict, managed: bool) -> None:
        self.given, self.early, self.managed = given, early, managed
        self.refused = ""
        if managed:
            from rclpy.lifecycle import LifecycleNode
            self.node: Node = LifecycleNode(parameters.NODE_NAME,
                                            parameter_overrides=overrides(given, typed))
        else:
            self.node = rclpy.create_node(parameters.NODE_NAME,
                                          parameter_overrides=overrides(given, typed))
        try:
            params.declare(self.node)
        except UsageError as err:      # a managed node still comes up: configure says why
            self.refused = str(err)

    def driver(self, opened: Optional[serial.Serial], claim_port: bool) -> Driver:
        """The settings checked, the port claimed (``claim_port``) and the capture open,
        then the Driver; ``startup.Refused`` says why not."""
        if self.refused:
            raise startup.Refused(self.refused, 2)
        try:
            s = make_settings(params.values(self.node), self.given)
        except UsageError as err:
            raise startup.Refused(str(err), 2) from err
        if claim_port:
            opened = startup.claim_or_refuse(s.port, s.baud)
        capture = startup.capture_for(s, opened, self.node.get_logger().info)
        try:
            driver = Driver(self.node, s, opened, capture)
        except (InvalidQosOverridesError, InvalidParameterTypeException) as err:
            raise startup.Refused("bad QoS override: {}".format(err), 2) from err
        warn_undeclared(self.node, self.early)
        return driver


def serve(maker: Maker, opened: Optional[serial.Serial]) -> int:
    """Make the driver now (or, managed, on configure), spin until a signal, then the
    stop frame last, whatever ended it. The unmanaged node exits 1 after a lasting
    internal fault (a managed one goes through on_error and stays)."""
    node = maker.node
    sys.setswitchinterval(startup.SWITCH_INTERVAL)
    driver: Optional[Driver] = None
    try:
        try:
            if maker.managed:
                end = owner(maker)
            else:
                driver = started(maker, opened)
                end = driver.shutdown
        except startup.Refused as err:
            node.get_logger().fatal(err.text)
            if opened is not None:
                opened.close()
            return startup.fail(err.text + (". " + USAGE if err.status == 2 else ""),
                                err.status)
        spinner = Spinner(node)
        try:
            spinner.start()
            startup.freeze()
            signal.sigwait(signals.EXIT_SIGNALS)
        finally:
            end()                  # the stop frame first, whatever the state
            spinner.stop()
            if maker.managed:
                finalize(node)
    finally:
        node.destroy_node()
    if spinner.error:
        return startup.fail("the executor ended with {}: exiting (respawn starts the node "
                            "again)".format(spinner.error), startup.FAULT_STATUS)
    return 0 if driver is None else startup.exit_status(driver)


def started(maker: Maker, opened: Optional[serial.Serial]) -> Driver:
    """The unmanaged node: its driver made and started now; a lasting internal fault
    wakes the main thread's sigwait (the node's own stop signal)."""
    driver = maker.driver(opened, False)
    main = threading.get_ident()       # serve() runs on the main thread
    driver.core.fault_end.on_fatal = lambda line: signal.pthread_kill(main, signal.SIGUSR1)
    try:
        startup.begin(driver)
    except BaseException:
        driver.shutdown("failed to start")
        raise
    return driver


def owner(maker: Maker) -> Callable[[], None]:
    """The managed node: the driver made on configure (``lifecycle``); what ends it."""
    from . import lifecycle
    node = maker.node
    if maker.refused:
        node.get_logger().error("{}: configure will fail until the node is started with "
                                "it fixed".format(maker.refused))
    managed = lifecycle.ManagedDriver(node, lambda: maker.driver(None, True))
    node.add_managed_entity(managed)
    node.get_logger().info("managed node: unconfigured, the port closed (ros2 lifecycle "
                           "set {} configure)".format(node.get_fully_qualified_name()))
    return managed.end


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


def finalize(node: Node) -> None:
    """Tell the graph the node is finalized, as rclcpp's lifecycle node does on exit."""
    try:
        node.trigger_shutdown()
    except (_rclpy.RCLError, RuntimeError):
        pass                       # finalized already


def overrides(given: dict, typed: Settings) -> List[rclpy.parameter.Parameter]:
    """The positional arguments as parameter values of their declared types (``typed``:
    the settings they make)."""
    return [rclpy.parameter.Parameter(k, value=getattr(typed, k)) for k in given]


class Spinner:
    """The executor on a thread of its own (owner: ``serve``); when it ends by itself, it
    ends the node too, and when an exception ended it, ``error`` says which (the node
    then exits 1: a node whose callbacks no longer run must not look alive)."""

    def __init__(self, node: Node) -> None:
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node)
        self._stopping = False
        self.error = ""
        self._main = threading.get_ident()        # made by serve(), on the main thread
        self._thread = threading.Thread(target=self._run, name="mctrl-executor", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        try:
            self.executor.spin()
        except Exception as err:   # the executor's guard: the node ends for it
            self.error = one_line(err)
            traceback.print_exc()
        finally:
            if not self._stopping:
                signal.pthread_kill(self._main, signal.SIGUSR1)

    def stop(self, timeout: float = 5.0) -> None:
        self._stopping = True
        self.executor.shutdown(timeout_sec=timeout)
        if self._thread.is_alive():
            self._thread.join(timeout)
