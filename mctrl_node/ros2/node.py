"""The MCtrlNode ROS 2 node: the vendor's driver on rclpy.

The same topics, services, parameters and safety as the ROS 1 node (docs/ros2.md):
what both generations do is ``common.node``'s; this module holds what is rclpy's: the
log, the clock, the subscriptions and services, live parameters, and the handles the
node keeps so that a managed node's cleanup destroys what it made. The start-up (the
executor, signals, managed or not) is ``ros2.startup``'s.
"""
from __future__ import annotations

import logging
from typing import Any, Callable, Dict, List, Optional

import serial
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.service import Service
from rclpy.subscription import Subscription
from sensor_msgs.msg import JointState
from std_srvs.srv import Empty, SetBool, Trigger

from dgvmsg.msg import DriverVelocity, MotionState

from ..common import messages, parameters, topics
from ..common.node import BaseDriver
from ..common.state import StateFeed
from ..common.status import Tasks
from ..core import motion
from ..core.capture import CaptureWriter
from ..core.settings import Settings
from . import params, qos
from .diagnostics import Diagnostics
from .state import StatePublisher
from .watch import CommandTypeWatch

NS = 1_000_000_000
#: How the node's entities are destroyed, by kind.
DESTROY = {Publisher: "destroy_publisher", Subscription: "destroy_subscription",
           Service: "destroy_service"}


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


class Driver(BaseDriver):
    """``common.node.BaseDriver`` on one rclpy node: its log, clock, topics, services
    and live parameters."""

    PRIVATE = "~/"

    def __init__(self, node: Node, s: Settings, opened: Optional[serial.Serial],
                 capture: Optional[CaptureWriter]) -> None:
        self.node = node
        self.log = node.get_logger()
        self._clock = node.get_clock()
        self.stamped = bool(node.get_parameter(parameters.STAMPED_CMD_VEL).value)
        self.type_watch = CommandTypeWatch(
            node, topics.CMD_VEL, TwistStamped if self.stamped else Twist,
            "Set {}:={}".format(parameters.STAMPED_CMD_VEL, str(not self.stamped).lower()))
        #: What this driver made on the node, by kind: destroyed by ``destroy_handles``.
        self.handles: List[Any] = []
        super().__init__(s, opened, capture)
        self.live = params.LiveParameters(node, lambda: self.settings, self.apply_settings)

    def refusal_texts(self) -> Dict[str, str]:
        return {motion.INACTIVE: " not obeyed: the node is inactive, its motors braked (ros2 "
                "lifecycle set {} activate)".format(self.node.get_fully_qualified_name())}

    def motion_texts(self) -> Dict[str, str]:
        return {motion.INACTIVE: "the node is inactive, its motors braked: ros2 lifecycle set "
                "{} activate".format(self.node.get_fully_qualified_name())}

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
        state = StatePublisher(self.node, self.settings, self.odometry)
        self.handles += state.topics.values()
        return state

    def make_diagnostics(self, tasks: Tasks) -> Callable[[], None]:
        diagnostics = Diagnostics(self.node, tasks, self.now, self._on_diagnostics)
        self.handles.append(diagnostics.publisher)
        return diagnostics.publish

    def make_motion_publisher(self) -> Callable[[motion.MotionState], None]:
        pub = self.node.create_publisher(MotionState, topics.MOTION_STATE, qos.LATCHED)
        self.handles.append(pub)
        return lambda state: pub.publish(messages.motion_state(MotionState(), state,
                                                               self.now(), self.settings))

    def subscribe(self) -> None:
        n = self.node
        cmd_vel = ((TwistStamped, self._on_cmd_vel_stamped) if self.stamped else
                   (Twist, lambda m: self.on_cmd_vel(m.linear.x, m.angular.z)))
        self.handles += [
            n.create_subscription(DriverVelocity, topics.CTRLCMD, lambda m: self.on_ctrlcmd(
                [(d.add, d.vrpm) for d in m.driver]), qos.COMMAND),
            n.create_subscription(cmd_vel[0], topics.CMD_VEL, cmd_vel[1], qos.COMMAND),
            n.create_subscription(JointState, topics.JOINT_COMMANDS,
                                  lambda m: self.on_joint_commands(m.name, m.velocity),
                                  qos.COMMAND),
            n.create_service(SetBool, "~/set_motors_enabled", self._on_set_enabled),
            n.create_service(Empty, "~/reset_odometry", self._on_reset_odometry),
            n.create_service(Trigger, "~/clear_fault", self._on_clear_fault)]

    def after_stop(self) -> None:
        self.live.close()

    def destroy_handles(self) -> None:
        """Destroy every publisher, subscription and service this driver made (a managed
        node's cleanup: a configure after it makes them again)."""
        handles, self.handles = self.handles, []
        for handle in handles:
            getattr(self.node, DESTROY[type(handle)])(handle)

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

    def _on_clear_fault(self, _req: Any, resp: Any) -> Any:
        resp.success, resp.message = self.clear_fault()
        return resp

    def _on_reset_odometry(self, _req: Any, resp: Any) -> Any:
        self.reset_odometry()
        return resp

