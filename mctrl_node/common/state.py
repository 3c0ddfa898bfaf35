"""Per feedback frame, the standard state both nodes publish: odometry, TF, joints, the
flags on a change, battery and climate every ``status_period``.

ROS-free: each node hands in its publishers by topic name, the message classes of its
ROS (the same names and fields on both) and how to ask a publisher whether anybody
listens. Messages are built only for topics somebody listens to, and the per-frame
ones (DriverEncounterS, odom, /tf, joint_states) are serialized once and only their
numbers rewritten per frame (``packed``): serializing them was most of a node's CPU
(docs/performance.md, "Measured choices").
"""
from __future__ import annotations

from typing import Any, Callable, Dict, List, NamedTuple, Optional, Tuple

from ..core import motion, protocol
from ..core.odometry import OdomState
from ..core.settings import Settings
from . import messages, packed
from .ros_time import NS
from .throttle import Warning
from .topics import BATTERY, ENCOUNTERS, HUMIDITY, JOINTS, ODOM, TEMPERATURE, TF


class MessageTypes(NamedTuple):
    """The message classes of one ROS generation, and how it names and serializes."""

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
    #: A stamp's fields and struct codes (``messages.Stamp``).
    stamp: messages.Stamp
    #: A message as the bytes its publisher sends.
    serialize: Callable[[Any], bytes]
    #: Serialized bytes as what the generation's publisher takes.
    wrap: Callable[[bytes], Any]
    #: A stamp message of the generation for the ROS clock's ns (made only for the
    #: messages not prebuilt: the per-frame ones take the two numbers).
    time: Callable[[int], Any]



def feedback_warnings(prev: Optional[protocol.Feedback],
                      fb: protocol.Feedback) -> List[Warning]:
    """The RC transmitter taking over, or a motor driver lost: once per change."""
    if prev is not None and prev.comm1 == fb.comm1:
        return []
    out: List[Warning] = []
    if fb.rc_active and (prev is None or not prev.rc_active):
        out.append(("rc", motion.words(motion.RC_OVERRIDE)))
    lost = fb.lost_wheels
    if lost:
        out.append(("driver", motion.words(motion.DRIVER_FAULT, wheels=", ".join(lost))))
    return out

class StateFeed:
    """What each feedback frame publishes, given the publishers by topic name."""

    def __init__(self, s: Settings, types: MessageTypes, topics: Dict[str, Any],
                 wanted: Callable[[Any], bool]) -> None:
        self.s = s
        self.types = types
        self.topics = topics
        self.wanted = wanted
        self._flag_state: Dict[str, Optional[bool]] = {name: None for name, _ in messages.FLAGS}
        self._flag_key: Optional[Tuple[int, int]] = None
        stamp, seq, ser = types.stamp, types.header_seq, types.serialize
        tf = types.TFMessage(transforms=[messages.new_transform(types.TransformStamped(), s)])
        self._tf = packed.Template(tf, messages.transform_fields(stamp), ser)
        self._odom = packed.Template(messages.new_odometry(types.Odometry(), s),
                                     messages.odometry_fields(stamp, seq), ser)
        self._joints = packed.Template(messages.new_joints(types.JointState(), s),
                                       messages.joint_fields(stamp, seq, len(s.joint_names)),
                                       ser)
        self._encounters = packed.Template(
            messages.new_encounters(types.EncounterV, types.Encounter, s.frame_id),
            messages.encounter_fields(stamp, types.status_field, seq), ser)
        self._seq = {ODOM: 0, JOINTS: 0}    # ROS 1's header.seq, per topic as rospy counts
        self._frames = 0
        self._last_status: Optional[float] = None

    def missed(self) -> int:
        """Messages that subscribers not reading missed (where the generation counts)."""
        return 0

    def on_frame(self, fb: protocol.Feedback, t: float, ns: int,
                 state: Optional[OdomState]) -> None:
        """Publish what one frame sets off, stamped ``ns`` (the ROS clock's): the frame
        itself, and ``state``, what the odometry made of it (None: nothing new)."""
        self._frames += 1
        sec, nsec = divmod(ns, NS)
        pub = self._listened(ENCOUNTERS)
        if pub is not None:
            pub.publish(self.types.wrap(self._encounters.fill(messages.encounter_values(
                self._frames, sec, nsec, fb))))
        if state is not None:
            self._publish_odom(state, sec, nsec)
        self._publish_flags(fb)
        if self._last_status is None or t - self._last_status >= self.s.status_period:
            self._last_status = t
            self._publish_status(fb, self.types.time(ns))

    def _listened(self, name: str) -> Optional[Any]:
        """The publisher of ``name`` when somebody listens to it, else None."""
        pub = self.topics.get(name)
        return pub if pub is not None and self.wanted(pub) else None

    def _next_seq(self, topic: str) -> int:
        """ROS 1's header.seq, counted per topic as rospy does (ROS 2 has none to fill)."""
        self._seq[topic] += 1
        return self._seq[topic]

    def _publish_odom(self, st: OdomState, sec: int, nsec: int) -> None:
        q = messages.yaw_quaternion(st.theta)
        wrap = self.types.wrap
        pub = self._listened(ODOM)
        if pub is not None:
            pub.publish(wrap(self._odom.fill(messages.odometry_values(
                self._next_seq(ODOM), sec, nsec, st, q))))
        pub = self._listened(TF)
        if pub is not None:
            pub.publish(wrap(self._tf.fill(messages.transform_values(sec, nsec, st, q))))
        pub = self._listened(JOINTS)
        if pub is not None:
            pub.publish(wrap(self._joints.fill(messages.joint_values(
                self._next_seq(JOINTS), sec, nsec, st))))

    def _publish_flags(self, fb: protocol.Feedback) -> None:
        key = (fb.obstacle, fb.comm1)   # the bytes every flag is read from
        if key == self._flag_key:
            return
        self._flag_key = key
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
