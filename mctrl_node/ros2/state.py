"""Standard state from the feedback frames on ROS 2: DriverEncounterS, and what
``common.state`` publishes (odometry, /tf, joints, battery, flags, climate) on rclpy
publishers. Fed from the link's reader thread, one call per valid feedback frame."""
from __future__ import annotations

from typing import Any, Dict

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from dgvmsg.msg import Encounter, EncounterV

from ..common import messages, state
from ..core import chassis, protocol
from ..core.odometry import Odometry as EncoderOdometry
from ..core.settings import Settings
from . import qos

TYPES = state.MessageTypes(Odometry, TransformStamped, TFMessage, JointState, BatteryState,
                           Temperature, RelativeHumidity, Bool)
#: Each topic's message class and QoS.
TOPICS = ((state.ODOM, Odometry, qos.STATE), (state.JOINTS, JointState, qos.STATE),
          (state.BATTERY, BatteryState, qos.STATE), (state.TEMPERATURE, Temperature, qos.STATE),
          (state.HUMIDITY, RelativeHumidity, qos.STATE))


class StatePublisher(state.StateFeed):
    """Every topic the feedback frames feed."""

    def __init__(self, node: Node, s: Settings, odometry: EncoderOdometry) -> None:
        def pub(cls: type, name: str, profile: Any, overridable: bool = True) -> Any:
            return node.create_publisher(
                cls, name, qos.own(profile), event_callbacks=qos.NO_EVENTS,
                qos_overriding_options=qos.overridable() if overridable else None)
        topics: Dict[str, Any] = {name: pub(cls, name, profile) for name, cls, profile in TOPICS}
        topics.update({name: pub(Bool, name, qos.LATCHED, overridable=False)
                       for name, _ in messages.FLAGS})
        if s.publish_tf:
            topics[state.TF] = pub(TFMessage, state.TF, qos.TF)
        super().__init__(s, odometry, TYPES, topics, lambda p: p.get_subscription_count() > 0)
        self._encounters = pub(EncounterV, "DriverEncounterS", qos.STATE)
        self._encounter_msg = EncounterV(cnt=[Encounter(devadd=a) for a in chassis.WHEEL_ADDRS])
        for e in self._encounter_msg.cnt:
            e.header.frame_id = s.frame_id

    def on_frame(self, fb: protocol.Feedback, t: float, stamp: Time) -> None:
        if self._encounters.get_subscription_count():
            self._encounters.publish(self._encounter_message(fb, stamp))
        super().on_frame(fb, t, stamp)

    def _encounter_message(self, fb: protocol.Feedback, stamp: Time) -> EncounterV:
        # One message, refilled per frame: publish() serializes it at once.
        out = self._encounter_msg
        for e, count, down in zip(out.cnt, fb.encoders, fb.driver_lost):
            e.header.stamp = stamp
            e.now = stamp
            e.encounter = count
            e.driv_status = 1 if down else 0
        return out
