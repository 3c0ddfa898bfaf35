"""The MCtrlNode ROS node: a drop-in replacement for the vendor's FourDriver driver.

``rosrun MCtrlNode MCtrlNode [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]``. Subscribes
``CtrlCmd`` (dgvmsg/DriverVelocity) and publishes ``DriverEncounterS``
(dgvmsg/EncounterV) for every feedback frame, as the vendor's node does
(docs/vendor-interface.md); beyond it, ``cmd_vel``, odometry, battery, bumpers and
diagnostics in standard messages. What both generations do is ``common.node``'s; this
module holds what is rospy's.
"""
from __future__ import annotations

import logging
import sys
from typing import Any, Callable, List, Optional

import rospy
import serial
from geometry_msgs.msg import Twist
from std_srvs.srv import Empty, EmptyResponse, SetBool, SetBoolResponse

from dgvmsg.msg import DriverVelocity

from ..common import intake, startup
from ..common.node import DriverNode
from ..common.state import StateFeed
from ..common.status import Tasks
from ..core.capture import CaptureWriter
from ..core.link import LinkError
from ..core.settings import NODE_NAME, USAGE, Settings, UsageError, make_settings, unknown
from .master_watch import MasterWatch
from .startup import claim_port, read_private_params, wait_for_master


class MCtrlNode(DriverNode):
    """``common.node.DriverNode`` on rospy: its log, clock, topics and services."""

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
        return Diagnostics(tasks, self.diagnostic_period()).publish

    def diagnostic_period(self) -> float:
        return float(rospy.get_param("~diagnostic_period", 1.0))

    def before_start(self) -> None:
        self._check_description()
        rospy.on_shutdown(self.shutdown)

    def subscribe(self) -> None:
        self._subs = [
            rospy.Subscriber("CtrlCmd", DriverVelocity,
                             lambda m: self.on_ctrlcmd([(d.add, d.VRPM) for d in m.driver]),
                             queue_size=1, tcp_nodelay=True),
            rospy.Subscriber("cmd_vel", Twist,
                             lambda m: self.on_cmd_vel(m.linear.x, m.angular.z),
                             queue_size=1, tcp_nodelay=True),
        ]
        self._services = [
            rospy.Service("~set_motors_enabled", SetBool, lambda req: SetBoolResponse(
                success=True, message=self.set_motors_enabled(bool(req.data)))),
            rospy.Service("~reset_odometry", Empty, self._on_reset_odometry),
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
            warning = intake.description_warning(str(text), self.settings)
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


def main(argv: Optional[List[str]] = None) -> int:
    startup.line_buffered()
    full_argv = list(sys.argv if argv is None else argv)
    argv = rospy.myargv(full_argv)
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(USAGE)
        return 0
    try:
        args = startup.command_line(argv)
    except UsageError as err:
        return startup.fail("{}. {}".format(err, USAGE), 2)
    try:
        wait_for_master()
        opened = claim_port(full_argv, args)
        rospy.init_node(NODE_NAME)
    except KeyboardInterrupt:
        return 130
    except LinkError as err:
        return startup.fail(startup.BUSY.format(err), 1)
    except rospy.ROSInitException as err:
        return startup.fail("cannot start the ROS node: {}".format(err), 1)
    return run(args, opened)


def run(args: dict, opened: Optional[serial.Serial]) -> int:
    """The registered node: check the parameters, then spin until shutdown."""
    params = read_private_params()
    try:
        settings = make_settings(params, args)
    except UsageError as err:
        return startup.bad_settings(err, USAGE, opened, rospy.logfatal)
    for name in unknown(params):
        rospy.logwarn("unknown parameter ~%s is ignored (a typo? see config/mctrl.yaml)", name)
    return startup.serve(settings, opened, MCtrlNode, lambda _node: rospy.spin(),
                         rospy.loginfo, rospy.logfatal)
