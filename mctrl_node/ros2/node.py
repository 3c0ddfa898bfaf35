"""The MCtrlNode ROS 2 node: the vendor's driver on rclpy.

The same topics, services, parameters and safety as the ROS 1 node (docs/ros2.md):
what both generations do is ``common.node``'s; this module holds what is rclpy's: the
log, the clock, the subscriptions and services, live parameters, and the handles the
node keeps so that a managed node's cleanup destroys what it made. The start-up (the
executor, signals, managed or not) is ``ros2.startup``'s.
"""
from __future__ import annotations

import logging
from typing import Any, List, Optional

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
from ..common.node import GOODBYE, NodeCore, Outputs, Ways
from ..common.ros_time import NS
from ..core import motion
from ..core.capture import CaptureWriter
from ..core.settings import Settings
from . import params, qos
from .diagnostics import Diagnostics
from .state import StatePublisher
from .watch import CommandTypeWatch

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


class Driver:
    """The node on one rclpy node: a ``common.node.NodeCore`` with rclpy's log, clock,
    topics, services and live parameters."""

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
        activate = "ros2 lifecycle set {} activate".format(node.get_fully_qualified_name())
        self.core = NodeCore(s, opened, capture, Ways(
            self.log.info, self.log.warning, self._link_logger(),
            lambda: self._clock.now().nanoseconds,
            motion.Voice(private="~/", activate=activate),
            lambda: not self._clock.ros_time_is_active, self.log.error))
        self.core.attach(self._outputs)
        self.live = params.LiveParameters(node, lambda: self.core.settings,
                                          self.core.apply_settings)

    @property
    def settings(self) -> Settings:
        return self.core.settings

    def info(self, text: str) -> None:
        self.log.info(text)

    def warn(self, text: str) -> None:
        self.log.warning(text)

    def set_active(self, active: bool) -> None:
        self.core.set_active(active)

    def _link_logger(self) -> logging.Logger:
        log = logging.getLogger("mctrl.link")
        log.setLevel(logging.INFO)
        log.propagate = False
        log.handlers = [ToRclpy(self.log)]
        return log

    def now(self) -> Any:
        return self._clock.now().to_msg()

    @property
    def fault(self) -> str:
        """The lasting internal fault that ends this driver ("" while none)."""
        return self.core.fault



    def _outputs(self, core: NodeCore) -> Outputs:
        state = StatePublisher(self.node, core.settings)
        self.handles += state.topics.values()
        diagnostics = Diagnostics(self.node, core.tasks, self.now, self._on_diagnostics)
        self.handles.append(diagnostics.publisher)
        pub = self.node.create_publisher(MotionState, topics.MOTION_STATE, qos.LATCHED)
        self.handles.append(pub)
        return Outputs(state, lambda st: pub.publish(messages.motion_state(
            MotionState(), st, self.now(), self.core.settings)), diagnostics.publish)

    def start(self) -> None:
        self.core.start(self._subscribe)

    def _subscribe(self) -> None:
        n, core = self.node, self.core
        cmd_vel = ((TwistStamped, self._on_cmd_vel_stamped) if self.stamped else
                   (Twist, lambda m: core.on_cmd_vel(m.linear.x, m.angular.z)))
        self.handles += [
            n.create_subscription(DriverVelocity, topics.CTRLCMD, lambda m: core.on_ctrlcmd(
                [(d.add, d.vrpm) for d in m.driver]), qos.COMMAND),
            n.create_subscription(cmd_vel[0], topics.CMD_VEL, cmd_vel[1], qos.COMMAND),
            n.create_subscription(JointState, topics.JOINT_COMMANDS,
                                  lambda m: core.on_joint_commands(m.name, m.velocity),
                                  qos.COMMAND),
            n.create_service(SetBool, "~/set_motors_enabled", self._on_set_enabled),
            n.create_service(Empty, "~/reset_odometry", self._on_reset_odometry),
            n.create_service(Trigger, "~/clear_fault", self._on_clear_fault)]

    def shutdown(self, reason: str = "") -> None:
        """The stop frame, then the live parameters' callback gone."""
        sent = self.core.shutdown()
        if sent is None:
            return
        self.live.close()
        if sent:
            self.info(GOODBYE)

    def destroy_handles(self) -> None:
        """Destroy every publisher, subscription and service this driver made (a managed
        node's cleanup: a configure after it makes them again)."""
        handles, self.handles = self.handles, []
        for handle in handles:
            getattr(self.node, DESTROY[type(handle)])(handle)

    def _on_cmd_vel_stamped(self, msg: TwistStamped) -> None:
        with self.core.faults.guard("cmd_vel"):
            stamp = msg.header.stamp
            age = None
            if stamp.sec or stamp.nanosec:  # a zero stamp is "now", as diff_drive_controller
                age = (self._clock.now().nanoseconds - stamp.sec * NS - stamp.nanosec) / NS
            self.core.on_cmd_vel(msg.twist.linear.x, msg.twist.angular.z, age)

    def _on_diagnostics(self) -> None:
        """Once per diagnostics period, on its thread: the graph checks."""
        for text in self.type_watch.check():
            self.warn(text)

    def _on_set_enabled(self, req: Any, resp: Any) -> Any:
        resp.message = self.core.set_motors_enabled(bool(req.data))
        resp.success = True
        return resp

    def _on_clear_fault(self, _req: Any, resp: Any) -> Any:
        resp.success, resp.message = self.core.clear_fault()
        return resp

    def _on_reset_odometry(self, _req: Any, resp: Any) -> Any:
        self.core.reset_odometry()
        return resp

