"""The MCtrlNode ROS node: a drop-in replacement for the vendor's FourDriver driver.

``rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]``. Subscribes
``CtrlCmd`` (dgvmsg/DriverVelocity) and publishes ``DriverEncounterS``
(dgvmsg/EncounterV) for every feedback frame, as the vendor's node does
(docs/vendor-interface.md); beyond it, ``cmd_vel``, odometry, battery, bumpers and
diagnostics in standard messages. What both generations do is ``common.node``'s; this
module holds what is rospy's (the start-up is ``ros.startup``'s).
"""
from __future__ import annotations

import logging
from typing import Any, Callable, List, Optional

import rospy
import serial
from geometry_msgs.msg import Twist
from std_srvs.srv import Empty, EmptyResponse, SetBool, SetBoolResponse, Trigger, TriggerResponse

from dgvmsg.msg import DriverVelocity, MotionState

from ..common import messages, startup, topics
from ..common.node import BaseDriver
from ..common.state import StateFeed
from ..common.status import Tasks
from ..core import motion
from ..core.capture import CaptureWriter
from ..core.settings import Settings
from .master_watch import MasterWatch


class Driver(BaseDriver):
    """``common.node.BaseDriver`` on rospy: its log, clock, topics and services."""

    def __init__(self, settings: Settings, opened: Optional[serial.Serial] = None,
                 capture: Optional[CaptureWriter] = None) -> None:
        self.log = logging.getLogger("rosout.mctrl")
        self._subs: List[rospy.Subscriber] = []
        self._services: List[rospy.Service] = []
        self.master_watch = MasterWatch()
        super().__init__(settings, opened, capture)

    def info(self, text: str) -> None:
        rospy.loginfo(text)

    def warn(self, text: str) -> None:
        rospy.logwarn(text)

    def goodbye(self, text: str) -> None:
        self.log.info(text)

    def link_logger(self) -> logging.Logger:
        return logging.getLogger("rosout.mctrl_link")

    def now(self) -> Any:
        return rospy.Time.now()

    def make_state(self) -> StateFeed:
        from .state import StatePublisher  # after the first frame: the message modules
        return StatePublisher(self.settings, self.odometry)  # take tens of ms to import

    def make_diagnostics(self, tasks: Tasks) -> Callable[[], None]:
        from .diagnostics import Diagnostics
        return Diagnostics(tasks).publish

    def make_motion_publisher(self) -> Callable[[motion.MotionState], None]:
        pub = rospy.Publisher(topics.MOTION_STATE, MotionState, queue_size=1, latch=True)

        def publish(state: motion.MotionState) -> None:
            try:
                pub.publish(messages.motion_state(MotionState(), state, rospy.Time.now(),
                                                  self.settings))
            except rospy.ROSException:
                pass                # shutting down
        return publish

    def before_start(self) -> None:
        self._check_description()
        rospy.on_shutdown(self.shutdown)

    def subscribe(self) -> None:
        self._subs = [
            rospy.Subscriber(topics.CTRLCMD, DriverVelocity,
                             lambda m: self.on_ctrlcmd([(d.add, d.VRPM) for d in m.driver]),
                             queue_size=1, tcp_nodelay=True),
            rospy.Subscriber(topics.CMD_VEL, Twist,
                             lambda m: self.on_cmd_vel(m.linear.x, m.angular.z),
                             queue_size=1, tcp_nodelay=True),
        ]
        self._services = [
            rospy.Service("~set_motors_enabled", SetBool, lambda req: SetBoolResponse(
                success=True, message=self.set_motors_enabled(bool(req.data)))),
            rospy.Service("~reset_odometry", Empty, self._on_reset_odometry),
            rospy.Service("~clear_fault", Trigger,
                          lambda _req: TriggerResponse(*self.clear_fault())),
        ]
        self.master_watch.start()

    def _on_reset_odometry(self, _req: Any) -> EmptyResponse:
        self.reset_odometry()
        return EmptyResponse()

    def _check_description(self) -> None:
        """The robot_description robot_state_publisher here uses (the nearest one, as it
        looks it up) against the odometry's geometry."""
        key = rospy.search_param("robot_description")
        text = rospy.get_param(key, "") if key else ""
        if text:
            warning = startup.description_warning(str(text), self.settings)
            if warning:
                rospy.logwarn(warning)

    def publish_frame(self, fb: Any, t: float) -> bool:
        try:
            return super().publish_frame(fb, t)
        except rospy.ROSException:
            return False  # shutting down

    def after_stop(self) -> None:
        self.master_watch.stop()
        for sub in self._subs:
            sub.unregister()

