"""Feedback -> standard message fields, the same on ROS 1 and ROS 2.

Each function fills a message object it is handed (a rospy or an rclpy one: the field
and constant names of nav_msgs, sensor_msgs and geometry_msgs are the same on both);
the node sets the stamps, whose types differ. Every float field gets a float: rclpy
refuses an int there.
"""
from __future__ import annotations

import math
from typing import Any, List, Optional, Sequence, Tuple

from ..core import chassis, protocol
from ..core.odometry import OdomState
from ..core.settings import Settings

NAN = float("nan")
#: ~battery_chemistry -> the BatteryState constant's name.
TECHNOLOGY = {
    "Li-ion": "POWER_SUPPLY_TECHNOLOGY_LION",
    "LiPo": "POWER_SUPPLY_TECHNOLOGY_LIPO",
    "LiFe": "POWER_SUPPLY_TECHNOLOGY_LIFE",
    "LiMn": "POWER_SUPPLY_TECHNOLOGY_LIMN",
    "NiMH": "POWER_SUPPLY_TECHNOLOGY_NIMH",
    "NiCd": "POWER_SUPPLY_TECHNOLOGY_NICD",
    "unknown": "POWER_SUPPLY_TECHNOLOGY_UNKNOWN",
}
#: The flag topics (latched / transient local), each with the feedback field it shows.
FLAGS: Tuple[Tuple[str, str], ...] = (("bumper/front", "front_bumper"),
                                      ("bumper/rear", "rear_bumper"),
                                      ("rc_override", "rc_active"))


def new_encounters(encounter_v: type, encounter: type, frame_id: str) -> Any:
    """dgvmsg/EncounterV with one Encounter per wheel (100 LF, 101 RF, 102 LB, 103 RB)."""
    out = encounter_v(cnt=[encounter(devadd=addr) for addr in chassis.WHEEL_ADDRS])
    for e in out.cnt:
        e.header.frame_id = frame_id
    return out


def encounters(m: Any, fb: protocol.Feedback, stamp: Any, status_field: str,
               seq: Optional[int]) -> Any:
    """The vendor's DriverEncounterS refilled from one frame: raw counts, a driver's
    status 1 when it is lost. ``status_field`` is DrivStatus (ROS 1) or driv_status
    (ROS 2); ``seq`` the frame count for ROS 1's header.seq (None: ROS 2 has none)."""
    for e, count, down in zip(m.cnt, fb.encoders, fb.driver_lost):
        if seq is not None:
            e.header.seq = seq
        e.header.stamp = stamp
        e.now = stamp
        e.encounter = count
        setattr(e, status_field, 1 if down else 0)
    return m


def diagonal(values: Sequence[float]) -> List[float]:
    """A 6x6 row-major covariance with ``values`` on its diagonal."""
    cov = [0.0] * 36
    for i, v in enumerate(values):
        cov[i * 7] = float(v)
    return cov


def yaw_quaternion(theta: float) -> Tuple[float, float]:
    """(z, w) of the rotation by ``theta`` about z."""
    return math.sin(theta / 2.0), math.cos(theta / 2.0)


def battery(m: Any, fb: protocol.Feedback, s: Settings) -> Any:
    """sensor_msgs/BatteryState with the ROS sign (current < 0 = discharging)."""
    cls = type(m)
    m.header.frame_id = s.base_frame
    m.design_capacity = float(s.battery_design_capacity)
    m.power_supply_technology = getattr(cls, TECHNOLOGY[s.battery_chemistry])
    m.power_supply_health = cls.POWER_SUPPLY_HEALTH_UNKNOWN
    m.charge = m.capacity = m.temperature = NAN
    m.present = not fb.bms_lost
    if fb.bms_lost:
        m.voltage = m.current = m.percentage = NAN
        m.power_supply_status = cls.POWER_SUPPLY_STATUS_UNKNOWN
        return m
    m.voltage = float(fb.voltage)
    m.current = float(fb.current)
    m.percentage = min(fb.soc, 100) / 100.0
    if fb.current_raw > 0:
        m.power_supply_status = cls.POWER_SUPPLY_STATUS_CHARGING
    elif fb.current_raw < 0:
        m.power_supply_status = cls.POWER_SUPPLY_STATUS_DISCHARGING
    elif fb.soc >= 100:
        m.power_supply_status = cls.POWER_SUPPLY_STATUS_FULL
    else:
        m.power_supply_status = cls.POWER_SUPPLY_STATUS_NOT_CHARGING
    return m


def temperature(m: Any, fb: protocol.Feedback, s: Settings) -> Any:
    """sensor_msgs/Temperature, degC."""
    m.header.frame_id = s.base_frame
    m.temperature = float(fb.temperature)
    m.variance = 0.0
    return m


def humidity(m: Any, fb: protocol.Feedback, s: Settings) -> Any:
    """sensor_msgs/RelativeHumidity, 0..1."""
    m.header.frame_id = s.base_frame
    m.relative_humidity = min(fb.humidity, 100) / 100.0
    m.variance = 0.0
    return m


def odometry(o: Any, st: OdomState, q: Tuple[float, float]) -> Any:
    """nav_msgs/Odometry's pose and twist (frames and covariances: ``new_odometry``)."""
    o.pose.pose.position.x = st.x
    o.pose.pose.position.y = st.y
    o.pose.pose.orientation.z, o.pose.pose.orientation.w = q
    o.twist.twist.linear.x = st.v
    o.twist.twist.angular.z = st.w
    return o


def new_odometry(o: Any, s: Settings) -> Any:
    """What stays the same in every odometry message."""
    o.header.frame_id = s.odom_frame
    o.child_frame_id = s.base_frame
    o.pose.covariance = diagonal(s.pose_covariance_diagonal)
    o.twist.covariance = diagonal(s.twist_covariance_diagonal)
    return o


def transform(tf: Any, st: OdomState, q: Tuple[float, float]) -> Any:
    """geometry_msgs/TransformStamped odom -> base (frames: ``new_transform``)."""
    tf.transform.translation.x = st.x
    tf.transform.translation.y = st.y
    tf.transform.rotation.z, tf.transform.rotation.w = q
    return tf


def new_transform(tf: Any, s: Settings) -> Any:
    tf.header.frame_id = s.odom_frame
    tf.child_frame_id = s.base_frame
    return tf


def joints(j: Any, st: OdomState, s: Settings) -> Any:
    """sensor_msgs/JointState of the four wheels (LF RF LB RB), rad and rad/s."""
    j.name = list(s.joint_names)
    j.position = [float(p) for p in st.wheel_pos]
    j.velocity = [float(v) for v in st.wheel_vel]
    return j
