"""Standard state from the feedback frames on ROS 2: DriverEncounterS, odometry, /tf,
joints, battery, bumpers, RC override, climate. Fed from the link's reader thread, one
call per valid feedback frame; a message is built only for a topic with subscribers."""
from __future__ import annotations

from typing import Dict, Optional

from builtin_interfaces.msg import Time
from dgvmsg.msg import Encounter, EncounterV
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from ..common import messages
from ..core import chassis, protocol
from ..core.odometry import OdomState, Odometry as EncoderOdometry
from ..core.settings import Settings
from . import qos


class StatePublisher:
    """Every topic the feedback frames feed."""

    def __init__(self, node: Node, s: Settings, odometry: EncoderOdometry) -> None:
        self.s = s
        self.odometry = odometry
        def pub(cls: type, name: str, profile):
            return node.create_publisher(cls, name, profile, event_callbacks=qos.NO_EVENTS)
        self._encounters = pub(EncounterV, "DriverEncounterS", qos.STATE)
        self._odom = pub(Odometry, "odom", qos.STATE)
        self._joints = pub(JointState, "joint_states", qos.STATE)
        self._tf = pub(TFMessage, "/tf", qos.TF) if s.publish_tf else None
        self._battery = pub(BatteryState, "battery", qos.STATE)
        self._temperature = pub(Temperature, "temperature", qos.STATE)
        self._humidity = pub(RelativeHumidity, "humidity", qos.STATE)
        self._flags = {name: pub(Bool, name, qos.LATCHED) for name, _ in messages.FLAGS}
        self._flag_state: Dict[str, Optional[bool]] = {name: None for name in self._flags}
        self._encounter_msg = EncounterV(cnt=[Encounter(devadd=a) for a in chassis.WHEEL_ADDRS])
        for e in self._encounter_msg.cnt:
            e.header.frame_id = s.frame_id
        self._tf_msg = TFMessage(transforms=[messages.new_transform(TransformStamped(), s)])
        self._odom_msg = messages.new_odometry(Odometry(), s)
        self._last_status: Optional[float] = None
        self._reset = False

    def reset_odometry(self) -> None:
        """Zero the pose at the next frame (applied in the reader thread, no lock needed)."""
        self._reset = True

    def on_frame(self, fb: protocol.Feedback, t: float, stamp: Time) -> None:
        if self._encounters.get_subscription_count():
            self._encounters.publish(self._encounter_message(fb, stamp))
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

    def _encounter_message(self, fb: protocol.Feedback, stamp: Time) -> EncounterV:
        # One message, refilled per frame: publish() serializes it at once.
        out = self._encounter_msg
        for e, count, down in zip(out.cnt, fb.encoders, fb.driver_lost):
            e.header.stamp = stamp
            e.now = stamp
            e.encounter = count
            e.driv_status = 1 if down else 0
        return out

    def _publish_odom(self, st: OdomState, stamp: Time) -> None:
        q = messages.yaw_quaternion(st.theta)
        if self._odom.get_subscription_count():
            o = messages.odometry(self._odom_msg, st, q)
            o.header.stamp = stamp
            self._odom.publish(o)
        if self._tf is not None and self._tf.get_subscription_count():
            tf = messages.transform(self._tf_msg.transforms[0], st, q)
            tf.header.stamp = stamp
            self._tf.publish(self._tf_msg)
        if self._joints.get_subscription_count():
            j = messages.joints(JointState(), st, self.s)
            j.header.stamp = stamp
            self._joints.publish(j)

    def _publish_flags(self, fb: protocol.Feedback) -> None:
        for name, field in messages.FLAGS:
            value = bool(getattr(fb, field))
            if self._flag_state[name] != value:
                self._flag_state[name] = value
                self._flags[name].publish(Bool(data=value))

    def _publish_status(self, fb: protocol.Feedback, stamp: Time) -> None:
        if self._battery.get_subscription_count():
            m = messages.battery(BatteryState(), fb, self.s)
            m.header.stamp = stamp
            self._battery.publish(m)
        if fb.sensor_lost:
            return
        for pub, cls, fill in ((self._temperature, Temperature, messages.temperature),
                               (self._humidity, RelativeHumidity, messages.humidity)):
            if pub.get_subscription_count():
                m = fill(cls(), fb, self.s)
                m.header.stamp = stamp
                pub.publish(m)
