"""Standard ROS state from the feedback frames: odometry, TF, joints, battery, sensors.

All topic names are relative, so a ``<group ns="robot1">`` runs several chassis on one
master. Fed from the link's reader thread, one call per valid feedback frame.
"""
from __future__ import annotations

from typing import Dict, Optional

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from ..common import messages
from ..core import protocol
from ..core.odometry import OdomState, Odometry as EncoderOdometry
from ..core.settings import Settings
from .publish import DirectPublisher


def battery_message(fb: protocol.Feedback, s: Settings, stamp: rospy.Time) -> BatteryState:
    """sensor_msgs/BatteryState with the ROS sign (current < 0 = discharging)."""
    m = messages.battery(BatteryState(), fb, s)
    m.header.stamp = stamp
    return m


class StatePublisher:
    """Publishes odom (+TF), joint_states, battery, bumpers, rc_override and climate."""

    def __init__(self, s: Settings, odometry: EncoderOdometry) -> None:
        self.s = s
        self.odometry = odometry
        # Per-frame topics: written from the reader's thread (see .publish).
        self._odom = DirectPublisher("odom", Odometry)
        self._joints = DirectPublisher("joint_states", JointState)
        self._battery = rospy.Publisher("battery", BatteryState, queue_size=2)
        self._temperature = rospy.Publisher("temperature", Temperature, queue_size=2)
        self._humidity = rospy.Publisher("humidity", RelativeHumidity, queue_size=2)
        self._flags: Dict[str, rospy.Publisher] = {
            name: rospy.Publisher(name, Bool, queue_size=1, latch=True)
            for name, _ in messages.FLAGS}
        self._flag_state: Dict[str, Optional[bool]] = {name: None for name in self._flags}
        # What tf2_ros.TransformBroadcaster does (one TFMessage on /tf), without its queue
        # thread and the tf2 import.
        self._tf = DirectPublisher("/tf", TFMessage) if s.publish_tf else None
        self._tf_msg = TFMessage(transforms=[messages.new_transform(TransformStamped(), s)])
        self._odom_msg = messages.new_odometry(Odometry(), s)
        self._last_status: Optional[float] = None
        self._reset = False

    def missed(self) -> int:
        """Messages that subscribers not reading missed (see .publish)."""
        return sum(p.missed for p in (self._odom, self._joints, self._tf) if p is not None)

    def reset_odometry(self) -> None:
        """Zero the pose at the next frame (applied in the reader thread, no lock needed)."""
        self._reset = True

    def on_frame(self, fb: protocol.Feedback, t: float, stamp: rospy.Time) -> None:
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

    def _publish_odom(self, st: OdomState, stamp: rospy.Time) -> None:
        # Messages are built only for topics somebody listens to: at 20..221 frames/s
        # building them is most of the node's CPU. One message of each is refilled per
        # frame (publish() serializes it at once).
        q = messages.yaw_quaternion(st.theta)
        if self._odom.get_num_connections():
            o = messages.odometry(self._odom_msg, st, q)
            o.header.stamp = stamp
            self._odom.publish(o)
        if self._tf is not None and self._tf.get_num_connections():
            tf = messages.transform(self._tf_msg.transforms[0], st, q)
            tf.header.stamp = stamp
            self._tf.publish(self._tf_msg)
        if self._joints.get_num_connections():
            j = messages.joints(JointState(), st, self.s)
            j.header.stamp = stamp
            self._joints.publish(j)

    def _publish_flags(self, fb: protocol.Feedback) -> None:
        for name, field in messages.FLAGS:
            value = getattr(fb, field)
            if self._flag_state[name] != value:
                self._flag_state[name] = value
                self._flags[name].publish(Bool(data=value))

    def _publish_status(self, fb: protocol.Feedback, stamp: rospy.Time) -> None:
        if self._battery.get_num_connections():
            self._battery.publish(battery_message(fb, self.s, stamp))
        if fb.sensor_lost:
            return
        for pub, cls, fill in ((self._temperature, Temperature, messages.temperature),
                               (self._humidity, RelativeHumidity, messages.humidity)):
            if pub.get_num_connections():
                m = fill(cls(), fb, self.s)
                m.header.stamp = stamp
                pub.publish(m)
