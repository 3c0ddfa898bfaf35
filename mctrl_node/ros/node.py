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
from typing import Any, List, Optional

import rospy
import serial
from geometry_msgs.msg import Twist
from std_srvs.srv import Empty, EmptyResponse, SetBool, SetBoolResponse, Trigger, TriggerResponse

from dgvmsg.msg import DriverVelocity, MotionState

from ..common import messages, startup, topics
from ..common.node import GOODBYE, NodeCore, Outputs, Ways
from ..core import motion
from ..core.capture import CaptureWriter
from ..core.settings import Settings
from .master_watch import MasterWatch


class Driver:
    """The node on rospy: a ``common.node.NodeCore`` with rospy's log, clock, topics
    and services."""

    def __init__(self, settings: Settings, opened: Optional[serial.Serial] = None,
                 capture: Optional[CaptureWriter] = None) -> None:
        self.log = logging.getLogger("rosout.mctrl")
        self._subs: List[rospy.Subscriber] = []
        self.master_watch = MasterWatch()
        self.core = NodeCore(settings, opened, capture, Ways(
            rospy.loginfo, rospy.logwarn, logging.getLogger("rosout.mctrl_link"),
            lambda: rospy.get_rostime().to_nsec(),
            wall=rospy.rostime.is_wallclock, error=rospy.logerr))
        # A lasting fault ends rospy.spin(): the stop frame, then exit 1 (respawn).
        self.core.fault_end.on_fatal = lambda line: rospy.signal_shutdown("internal fault: " + line)
        self.core.attach(self._outputs)

    @property
    def settings(self) -> Settings:
        return self.core.settings

    @property
    def fault(self) -> str:
        return self.core.fault

    def info(self, text: str) -> None:
        rospy.loginfo(text)

    def warn(self, text: str) -> None:
        rospy.logwarn(text)

    def _outputs(self, core: NodeCore) -> Outputs:
        from .diagnostics import Diagnostics  # after the first frame: the message
        from .state import StatePublisher  # modules take tens of ms to import
        pub = rospy.Publisher(topics.MOTION_STATE, MotionState, queue_size=1, latch=True)

        def publish(state: motion.MotionState) -> None:
            try:
                pub.publish(messages.motion_state(MotionState(), state, rospy.Time.now(),
                                                  self.settings))
            except rospy.ROSException:
                pass                # shutting down
        return Outputs(StatePublisher(core.settings), publish,
                       Diagnostics(core.tasks).publish)

    def start(self) -> None:
        self._check_description()
        rospy.on_shutdown(self.shutdown)
        self.core.start(self._subscribe)

    def _subscribe(self) -> None:
        core = self.core
        self._subs = [
            rospy.Subscriber(topics.CTRLCMD, DriverVelocity,
                             lambda m: core.on_ctrlcmd([(d.add, d.VRPM) for d in m.driver]),
                             queue_size=1, tcp_nodelay=True),
            rospy.Subscriber(topics.CMD_VEL, Twist,
                             lambda m: core.on_cmd_vel(m.linear.x, m.angular.z),
                             queue_size=1, tcp_nodelay=True),
        ]
        # rospy keeps each service registered until shutdown: no handle to hold
        rospy.Service("~set_motors_enabled", SetBool, lambda req: SetBoolResponse(
            success=True, message=core.set_motors_enabled(bool(req.data))))
        rospy.Service("~reset_odometry", Empty, self._on_reset_odometry)
        rospy.Service("~clear_fault", Trigger, lambda _req: TriggerResponse(*core.clear_fault()))
        self.master_watch.start()

    def _on_reset_odometry(self, _req: Any) -> EmptyResponse:
        self.core.reset_odometry()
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

    def shutdown(self, reason: str = "") -> None:
        """The stop frame, then the master watch and the subscriptions; the last line
        through Python's log (rospy's may be shut down already)."""
        sent = self.core.shutdown()
        if sent is None:
            return
        self.master_watch.stop()
        for sub in self._subs:
            sub.unregister()
        if sent:
            self.log.info(GOODBYE)
