"""Per feedback frame, the standard state both nodes publish: odometry, TF, joints, the
flags on a change, battery and climate every ``status_period``.

ROS-free: each node hands in its publishers by topic name, the message classes of its
ROS (the same names and fields on both) and how to ask a publisher whether anybody
listens. Messages are built only for topics somebody listens to: building them is most
of a node's CPU (docs/performance.md, "Measured choices"). One odometry, one TF and one
DriverEncounterS message are refilled per frame (publish() serializes at once).
"""
from __future__ import annotations

from typing import Any, Callable, Dict, NamedTuple, Optional

from ..core import joints, protocol
from ..core.odometry import Odometry as EncoderOdometry
from ..core.odometry import OdomState
from ..core.settings import Settings
from . import messages


class MessageTypes(NamedTuple):
    """The message classes of one ROS generation, and how its dgvmsg names a field."""

    Odometry: type
    TransformStamped: type
    TFMessage: type
    JointState: type
    BatteryState: type
    Temperature: type
    RelativeHumidity: type
    Bool: type
    EncounterV: type
    Encounter: type
    #: Encounter's driver status field: DrivStatus (ROS 1), driv_status (ROS 2).
    status_field: str
    #: The header has a seq (ROS 1).
    header_seq: bool


#: Topic names, as the nodes create them (``odom`` and ``/tf`` absent when ``publish_odom``
#: and ``publish_tf`` are false).
ENCOUNTERS = "DriverEncounterS"
ODOM, JOINTS, TF, BATTERY = "odom", joints.STATE_TOPIC, "/tf", "battery"
TEMPERATURE, HUMIDITY = "temperature", "humidity"


class StateFeed:
    """What each feedback frame publishes, given the publishers by topic name."""

    def __init__(self, s: Settings, odometry: EncoderOdometry, types: MessageTypes,
                 topics: Dict[str, Any], wanted: Callable[[Any], bool]) -> None:
        self.s = s
        self.odometry = odometry
        self.types = types
        self.topics = topics
        self.wanted = wanted
        self._flag_state: Dict[str, Optional[bool]] = {name: None for name, _ in messages.FLAGS}
        self._tf_msg = types.TFMessage(
            transforms=[messages.new_transform(types.TransformStamped(), s)])
        self._odom_msg = messages.new_odometry(types.Odometry(), s)
        self._encounter_msg = messages.new_encounters(types.EncounterV, types.Encounter,
                                                      s.frame_id)
        self._frames = 0
        self._last_status: Optional[float] = None
        self._reset = False

    def missed(self) -> int:
        """Messages that subscribers not reading missed (where the generation counts)."""
        return 0

    def reset_odometry(self) -> None:
        """Zero the pose at the next frame (applied in the reader thread, no lock needed)."""
        self._reset = True

    def on_frame(self, fb: protocol.Feedback, t: float, stamp: Any) -> None:
        self._frames += 1
        pub = self._listened(ENCOUNTERS)
        if pub is not None:
            # One message, refilled per frame: publish() serializes it at once, and
            # building five message objects per frame was most of this topic's cost.
            pub.publish(messages.encounters(
                self._encounter_msg, fb, stamp, self.types.status_field,
                self._frames if self.types.header_seq else None))
        if self._reset:
            self._reset = False
            self.odometry.reset()
        state = self.odometry.update(fb.encoders, t)
        if state is not None:
            self._publish_odom(state, stamp)
        self._publish_flags(fb)
        if self._last_status is None or t - self._last_status >= self.s.status_period:
            self._last_status = t
            self._publish_status(fb, stamp)

    def _listened(self, name: str) -> Optional[Any]:
        """The publisher of ``name`` when somebody listens to it, else None."""
        pub = self.topics.get(name)
        return pub if pub is not None and self.wanted(pub) else None

    def _publish_odom(self, st: OdomState, stamp: Any) -> None:
        q = messages.yaw_quaternion(st.theta)
        pub = self._listened(ODOM)
        if pub is not None:
            o = messages.odometry(self._odom_msg, st, q)
            o.header.stamp = stamp
            pub.publish(o)
        pub = self._listened(TF)
        if pub is not None:
            messages.transform(self._tf_msg.transforms[0], st, q).header.stamp = stamp
            pub.publish(self._tf_msg)
        pub = self._listened(JOINTS)
        if pub is not None:
            j = messages.joints(self.types.JointState(), st, self.s)
            j.header.stamp = stamp
            pub.publish(j)

    def _publish_flags(self, fb: protocol.Feedback) -> None:
        for name, field in messages.FLAGS:
            value = bool(getattr(fb, field))
            if self._flag_state[name] != value:
                self._flag_state[name] = value
                self.topics[name].publish(self.types.Bool(data=value))

    def _publish_status(self, fb: protocol.Feedback, stamp: Any) -> None:
        t = self.types
        kinds = [(BATTERY, t.BatteryState, messages.battery)]
        if not fb.sensor_lost:
            kinds += [(TEMPERATURE, t.Temperature, messages.temperature),
                      (HUMIDITY, t.RelativeHumidity, messages.humidity)]
        for name, cls, fill in kinds:
            pub = self._listened(name)
            if pub is not None:
                m = fill(cls(), fb, self.s)
                m.header.stamp = stamp
                pub.publish(m)
