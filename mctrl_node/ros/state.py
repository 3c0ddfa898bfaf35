"""Standard ROS state from the feedback frames: odometry, TF, joints, battery, sensors.

All topic names are relative, so a ``<group ns="robot1">`` runs several chassis on one
master. Fed from the link's reader thread, one call per valid feedback frame; what each
frame publishes is ``common.state``'s, the publishers are rospy's.
"""
from __future__ import annotations

import io
from typing import Any, Dict

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from dgvmsg.msg import Encounter, EncounterV

from ..common import messages, packed, state, topics
from ..common.ros_time import NS
from ..core.settings import Settings
from .publish import DirectPublisher


def serialize(msg: Any) -> bytes:
    """What genpy writes for ``msg`` (rospy adds the length and, for a header, the seq)."""
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


TYPES = state.MessageTypes(Odometry, TransformStamped, TFMessage, JointState, BatteryState,
                           Temperature, RelativeHumidity, Bool, EncounterV, Encounter,
                           status_field="DrivStatus", header_seq=True,
                           stamp=(("secs", "I"), ("nsecs", "I")), serialize=serialize,
                           wrap=packed.Prebuilt, time=lambda ns: rospy.Time(*divmod(ns, NS)))


def listened(pub: Any) -> bool:
    """Whether anybody subscribes to ``pub``: a DirectPublisher's own quick answer, a
    rospy publisher's count."""
    return pub.listened() if isinstance(pub, DirectPublisher) else pub.get_num_connections() > 0


class StatePublisher(state.StateFeed):
    """Publishes DriverEncounterS, odom (+TF), joint_states, battery, bumpers,
    rc_override and climate."""

    def __init__(self, s: Settings) -> None:
        # Per-frame topics: written from the reader's thread (see .publish). /tf is what
        # tf2_ros.TransformBroadcaster does (one TFMessage), without its queue thread.
        pubs: Dict[str, Any] = {
            topics.ENCOUNTERS: DirectPublisher(topics.ENCOUNTERS, EncounterV),
            topics.JOINTS: DirectPublisher(topics.JOINTS, JointState)}
        if s.publish_odom:
            pubs[topics.ODOM] = DirectPublisher(topics.ODOM, Odometry)
        if s.publish_tf:
            pubs[topics.TF] = DirectPublisher(topics.TF, TFMessage)
        self._direct = list(pubs.values())
        pubs.update({name: rospy.Publisher(name, cls, queue_size=2) for name, cls in (
            (topics.BATTERY, BatteryState), (topics.TEMPERATURE, Temperature),
            (topics.HUMIDITY, RelativeHumidity))})
        pubs.update({name: rospy.Publisher(name, Bool, queue_size=1, latch=True)
                       for name, _ in messages.FLAGS})
        super().__init__(s, TYPES, pubs, listened)

    def on_frame(self, fb: Any, t: float, ns: int, state: Any) -> None:
        try:
            super().on_frame(fb, t, ns, state)
        except rospy.ROSException:
            pass          # shutting down: the frame's work is done, its messages not sent

    def missed(self) -> int:
        """Messages that subscribers not reading missed (see .publish)."""
        return sum(p.missed for p in self._direct)
