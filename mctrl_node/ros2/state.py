"""Standard state from the feedback frames on ROS 2: what ``common.state`` publishes
(DriverEncounterS, odometry, /tf, joints, battery, flags, climate) on rclpy publishers.
Fed from the link's reader thread, one call per valid feedback frame."""
from __future__ import annotations

from typing import Any, Dict

from builtin_interfaces.msg import Time
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from dgvmsg.msg import Encounter, EncounterV

from ..common import messages, state, topics
from ..common.ros_time import NS
from ..core.settings import Settings
from . import qos

#: How far rmw's size estimate may run past a message's end, bytes (alignment).
ESTIMATE_SLACK = 16


def serialize(msg: Any) -> bytes:
    """``msg`` in CDR, as a publisher sends it. rclpy's serialize_message returns rmw's
    estimate of the size, which can run past the message's end (trailing bytes that a
    strict reader, rosbags, refuses): cut to the shortest prefix that reads back."""
    data = serialize_message(msg)
    for end in range(max(4, len(data) - ESTIMATE_SLACK), len(data)):
        try:
            if deserialize_message(data[:end], type(msg)) == msg:
                return data[:end]
        except _rclpy.RMWError:
            continue
    return data


TYPES = state.MessageTypes(Odometry, TransformStamped, TFMessage, JointState, BatteryState,
                           Temperature, RelativeHumidity, Bool, EncounterV, Encounter,
                           status_field="driv_status", header_seq=False,
                           stamp=(("sec", "i"), ("nanosec", "I")),
                           serialize=serialize, wrap=lambda data: data,
                           time=lambda ns: Time(sec=ns // NS, nanosec=ns % NS))
#: Each topic's message class and QoS.
TOPICS = ((topics.ENCOUNTERS, EncounterV, qos.STATE), (topics.JOINTS, JointState, qos.STATE),
          (topics.BATTERY, BatteryState, qos.STATE),
          (topics.TEMPERATURE, Temperature, qos.STATE),
          (topics.HUMIDITY, RelativeHumidity, qos.STATE))


class StatePublisher(state.StateFeed):
    """Every topic the feedback frames feed."""

    def __init__(self, node: Node, s: Settings) -> None:
        def pub(cls: type, name: str, profile: Any, overridable: bool = True) -> Any:
            return node.create_publisher(
                cls, name, qos.own(profile), event_callbacks=qos.NO_EVENTS,
                qos_overriding_options=qos.overridable() if overridable else None)
        pubs: Dict[str, Any] = {name: pub(cls, name, profile) for name, cls, profile in TOPICS}
        pubs.update({name: pub(Bool, name, qos.LATCHED, overridable=False)
                       for name, _ in messages.FLAGS})
        if s.publish_odom:
            pubs[topics.ODOM] = pub(Odometry, topics.ODOM, qos.STATE)
        if s.publish_tf:
            pubs[topics.TF] = pub(TFMessage, topics.TF, qos.TF)
        super().__init__(s, TYPES, pubs, lambda p: p.get_subscription_count() > 0)
