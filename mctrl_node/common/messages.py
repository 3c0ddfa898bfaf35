"""Feedback -> standard message fields, the same on ROS 1 and ROS 2.

Each ``new_*`` function fills what stays the same in a message object it is handed (a
rospy or an rclpy one: the field and constant names of nav_msgs, sensor_msgs and
geometry_msgs are the same on both); the ``*_fields`` lists name the numbers that change
per frame, which ``packed.Template`` rewrites in the serialized message. Every float
field gets a float: rclpy refuses an int there.
"""
from __future__ import annotations

import math
from typing import Any, List, Sequence, Tuple

from ..core import chassis, protocol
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


def new_odometry(o: Any, s: Settings) -> Any:
    """What stays the same in every odometry message."""
    o.header.frame_id = s.odom_frame
    o.child_frame_id = s.base_frame
    o.pose.covariance = diagonal(s.pose_covariance_diagonal)
    o.twist.covariance = diagonal(s.twist_covariance_diagonal)
    return o


def new_transform(tf: Any, s: Settings) -> Any:
    tf.header.frame_id = s.odom_frame
    tf.child_frame_id = s.base_frame
    return tf


def new_joints(j: Any, s: Settings) -> Any:
    """sensor_msgs/JointState of the four wheels (LF RF LB RB): names, four of each."""
    j.name = list(s.joint_names)
    j.position = [0.0] * len(s.joint_names)
    j.velocity = [0.0] * len(s.joint_names)
    return j


# --- what changes per frame: each message's numbers, in the order they are serialized ---
#: A generation's stamp: its two field names and struct codes (ROS 1 secs/nsecs uint32,
#: ROS 2 sec int32 / nanosec uint32).
Stamp = Tuple[Tuple[str, str], Tuple[str, str]]


def stamp_fields(prefix: str, stamp: Stamp) -> List[Tuple[str, str]]:
    return [(prefix + "." + name, code) for name, code in stamp]


def encounter_fields(stamp: Stamp, status_field: str, seq: bool) -> List[Tuple[str, str]]:
    """DriverEncounterS: per wheel the header's seq (ROS 1) and stamp, ``now``, the count
    and the driver status."""
    out: List[Tuple[str, str]] = []
    for k in range(len(chassis.WHEEL_ADDRS)):
        e = "cnt[{}]".format(k)
        out += [(e + ".header.seq", "I")] if seq else []
        out += stamp_fields(e + ".header.stamp", stamp) + stamp_fields(e + ".now", stamp)
        out += [(e + ".encounter", "I"), (e + "." + status_field, "H")]
    return out


def odometry_fields(stamp: Stamp, seq: bool) -> List[Tuple[str, str]]:
    """nav_msgs/Odometry: stamp, x, y, yaw's z and w, v, w (frames, covariances fixed)."""
    return (([("header.seq", "I")] if seq else []) + stamp_fields("header.stamp", stamp) +
            [("pose.pose.position.x", "d"), ("pose.pose.position.y", "d"),
             ("pose.pose.orientation.z", "d"), ("pose.pose.orientation.w", "d"),
             ("twist.twist.linear.x", "d"), ("twist.twist.angular.z", "d")])


def transform_fields(stamp: Stamp) -> List[Tuple[str, str]]:
    """tf2_msgs/TFMessage of odom -> base: stamp, x, y, yaw's z and w."""
    t = "transforms[0]"
    return stamp_fields(t + ".header.stamp", stamp) + [
        (t + ".transform.translation.x", "d"), (t + ".transform.translation.y", "d"),
        (t + ".transform.rotation.z", "d"), (t + ".transform.rotation.w", "d")]


def joint_fields(stamp: Stamp, seq: bool, count: int) -> List[Tuple[str, str]]:
    """sensor_msgs/JointState: stamp, each wheel's position (rad), then velocity (rad/s)."""
    return (([("header.seq", "I")] if seq else []) + stamp_fields("header.stamp", stamp) +
            [("position[{}]".format(i), "d") for i in range(count)] +
            [("velocity[{}]".format(i), "d") for i in range(count)])
