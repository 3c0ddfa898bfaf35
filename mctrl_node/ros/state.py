"""Standard ROS state from the feedback frames: odometry, TF, joints, battery, sensors.

All topic names are relative, so a ``<group ns="robot1">`` runs several chassis on one
master. Fed from the link's reader thread, one call per valid feedback frame.
"""
from __future__ import annotations

import math
from typing import Dict, Optional

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState, JointState, RelativeHumidity, Temperature
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from ..core import protocol
from ..core.odometry import OdomState, Odometry as EncoderOdometry
from ..core.settings import Settings
from .publish import DirectPublisher

_TECHNOLOGY = {
    "Li-ion": BatteryState.POWER_SUPPLY_TECHNOLOGY_LION,
    "LiPo": BatteryState.POWER_SUPPLY_TECHNOLOGY_LIPO,
    "LiFe": BatteryState.POWER_SUPPLY_TECHNOLOGY_LIFE,
    "LiMn": BatteryState.POWER_SUPPLY_TECHNOLOGY_LIMN,
    "NiMH": BatteryState.POWER_SUPPLY_TECHNOLOGY_NIMH,
    "NiCd": BatteryState.POWER_SUPPLY_TECHNOLOGY_NICD,
    "unknown": BatteryState.POWER_SUPPLY_TECHNOLOGY_UNKNOWN,
}
NAN = float("nan")


def _diag(values) -> list:
    cov = [0.0] * 36
    for i, v in enumerate(values):
        cov[i * 7] = v
    return cov


def battery_message(fb: protocol.Feedback, s: Settings, stamp: rospy.Time) -> BatteryState:
    """sensor_msgs/BatteryState with the ROS sign (current < 0 = discharging)."""
    m = BatteryState()
    m.header.stamp = stamp
    m.header.frame_id = s.base_frame
    m.design_capacity = s.battery_design_capacity
    m.power_supply_technology = _TECHNOLOGY[s.battery_chemistry]
    m.power_supply_health = BatteryState.POWER_SUPPLY_HEALTH_UNKNOWN
    m.charge = m.capacity = m.temperature = NAN
    m.present = not fb.bms_lost
    if fb.bms_lost:
        m.voltage = m.current = m.percentage = NAN
        m.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_UNKNOWN
        return m
    m.voltage = fb.voltage
    m.current = fb.current
    m.percentage = min(fb.soc, 100) / 100.0
    if fb.current_raw > 0:
        m.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_CHARGING
    elif fb.current_raw < 0:
        m.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_DISCHARGING
    elif fb.soc >= 100:
        m.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_FULL
    else:
        m.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_NOT_CHARGING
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
            for name in ("bumper/front", "bumper/rear", "rc_override")}
        self._flag_state: Dict[str, Optional[bool]] = {name: None for name in self._flags}
        # What tf2_ros.TransformBroadcaster does (one TFMessage on /tf), without its queue
        # thread and the tf2 import.
        self._tf = DirectPublisher("/tf", TFMessage) if s.publish_tf else None
        self._tf_msg = TFMessage(transforms=[self._new_transform()])
        self._pose_cov = _diag(s.pose_covariance_diagonal)
        self._twist_cov = _diag(s.twist_covariance_diagonal)
        self._odom_msg = self._new_odometry()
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
        # building them is most of the node's CPU.
        s = self.s
        qz, qw = math.sin(st.theta / 2.0), math.cos(st.theta / 2.0)
        if self._odom.get_num_connections():
            self._odom.publish(self._odometry(st, stamp, qz, qw))
        if self._tf is not None and self._tf.get_num_connections():
            tf = self._tf_msg.transforms[0]
            tf.header.stamp = stamp
            tf.transform.translation.x = st.x
            tf.transform.translation.y = st.y
            tf.transform.rotation.z = qz
            tf.transform.rotation.w = qw
            self._tf.publish(self._tf_msg)
        if self._joints.get_num_connections():
            j = JointState()
            j.header.stamp = stamp
            j.name = list(s.joint_names)
            j.position = list(st.wheel_pos)
            j.velocity = list(st.wheel_vel)
            self._joints.publish(j)

    def _odometry(self, st: OdomState, stamp: rospy.Time, qz: float,
                  qw: float) -> Odometry:
        # One message refilled per frame (publish() serializes it at once).
        o = self._odom_msg
        o.header.stamp = stamp
        o.pose.pose.position.x = st.x
        o.pose.pose.position.y = st.y
        o.pose.pose.orientation.z = qz
        o.pose.pose.orientation.w = qw
        o.twist.twist.linear.x = st.v
        o.twist.twist.angular.z = st.w
        return o

    def _new_transform(self) -> TransformStamped:
        tf = TransformStamped()
        tf.header.frame_id = self.s.odom_frame
        tf.child_frame_id = self.s.base_frame
        return tf

    def _new_odometry(self) -> Odometry:
        o = Odometry()
        o.header.frame_id = self.s.odom_frame
        o.child_frame_id = self.s.base_frame
        o.pose.covariance = self._pose_cov
        o.twist.covariance = self._twist_cov
        return o

    def _publish_flags(self, fb: protocol.Feedback) -> None:
        for name, value in (("bumper/front", fb.front_bumper), ("bumper/rear", fb.rear_bumper),
                            ("rc_override", fb.rc_active)):
            if self._flag_state[name] != value:
                self._flag_state[name] = value
                self._flags[name].publish(Bool(data=value))

    def _publish_status(self, fb: protocol.Feedback, stamp: rospy.Time) -> None:
        if self._battery.get_num_connections():
            self._battery.publish(battery_message(fb, self.s, stamp))
        if fb.sensor_lost:
            return
        if self._temperature.get_num_connections():
            self._temperature.publish(self._temperature_message(fb, stamp))
        if self._humidity.get_num_connections():
            self._humidity.publish(self._humidity_message(fb, stamp))

    def _temperature_message(self, fb: protocol.Feedback, stamp: rospy.Time) -> Temperature:
        t = Temperature()
        t.header.stamp = stamp
        t.header.frame_id = self.s.base_frame
        t.temperature = float(fb.temperature)
        t.variance = 0.0
        return t

    def _humidity_message(self, fb: protocol.Feedback, stamp: rospy.Time) -> RelativeHumidity:
        h = RelativeHumidity()
        h.header.stamp = stamp
        h.header.frame_id = self.s.base_frame
        h.relative_humidity = min(fb.humidity, 100) / 100.0
        h.variance = 0.0
        return h
