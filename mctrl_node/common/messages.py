"""Feedback -> standard message fields, the same on ROS 1 and ROS 2.

Each ``new_*`` function fills what stays the same in a message object it is handed (a
rospy or an rclpy one: the field and constant names of nav_msgs, sensor_msgs and
geometry_msgs are the same on both); the ``*_fields`` lists name the numbers that change
per frame, which ``packed.Template`` rewrites in the serialized message, and the
``*_values`` beside each give them their values by the same names. Every float field
gets a float: rclpy refuses an int there.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..core import chassis, protocol
from ..core.covariance import FLOOR, LATERAL_SPEED_VARIANCE
from ..core.motion import MotionState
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


#: The 6x6 covariances' axes, in their order.
X, Y, Z, ROLL, PITCH, YAW = range(6)


def new_odometry(o: Any, s: Settings) -> Any:
    """What stays the same in every odometry message: the frames, and the covariances'
    axes the odometry does not measure (the diagonals' z, roll, pitch; the lateral
    speed's small variance). x, y and yaw change per frame (``ODOMETRY``)."""
    o.header.frame_id = s.odom_frame
    o.child_frame_id = s.base_frame
    pose = [FLOOR if i in (X, Y, YAW) else v for i, v in enumerate(s.pose_covariance_diagonal)]
    twist = [LATERAL_SPEED_VARIANCE if i == Y else 0.0 if i in (X, YAW) else v
             for i, v in enumerate(s.twist_covariance_diagonal)]
    o.pose.covariance = diagonal(pose)
    o.twist.covariance = diagonal(twist)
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


def motion_state(m: Any, state: MotionState, stamp: Any, s: Settings) -> Any:
    """dgvmsg/MotionState: can_move, the reason keys, the line for a person."""
    m.header.stamp = stamp
    m.header.frame_id = s.base_frame
    m.can_move = state.can_move
    m.reasons = list(state.reasons)
    m.detail = state.detail
    return m


# --- what changes per frame: each message's numbers by name, and their values ---------
#: A generation's stamp: its two field names and struct codes (ROS 1 secs/nsecs uint32,
#: ROS 2 sec int32 / nanosec uint32).
Stamp = Tuple[Tuple[str, str], Tuple[str, str]]
#: What ``packed.Template.fill`` takes: each number's value by its name.
Values = Dict[str, Any]
SEQ, SEC, NSEC = "seq", "sec", "nsec"
WHEELS = range(len(chassis.WHEEL_ADDRS))


def header_fields(prefix: str, stamp: Stamp, seq: bool) -> List[Tuple[str, str, str]]:
    """A header's numbers: ROS 1's seq (when ``seq``) and the stamp."""
    (sec, sec_code), (nsec, nsec_code) = stamp
    return (([(prefix + ".seq", "I", SEQ)] if seq else []) +
            [(prefix + ".stamp." + sec, sec_code, SEC),
             (prefix + ".stamp." + nsec, nsec_code, NSEC)])


def encounter_fields(stamp: Stamp, status_field: str, seq: bool) -> List[Tuple[str, str, str]]:
    """DriverEncounterS: per wheel the header (one seq and stamp for all four), ``now``
    (the same stamp), the count and the driver status."""
    (sec, sec_code), (nsec, nsec_code) = stamp
    out: List[Tuple[str, str, str]] = []
    for k in WHEELS:
        e = "cnt[{}]".format(k)
        out += header_fields(e + ".header", stamp, seq)
        out += [(e + ".now." + sec, sec_code, SEC), (e + ".now." + nsec, nsec_code, NSEC),
                (e + ".encounter", "I", "encounter{}".format(k)),
                (e + "." + status_field, "H", "status{}".format(k))]
    return out


def encounter_values(seq: Optional[int], sec: int, nsec: int,
                     fb: protocol.Feedback) -> Values:
    """``encounter_fields``' values for one frame (``seq`` None on ROS 2)."""
    e, lost = fb.encoders, fb.driver_lost
    return {SEQ: seq, SEC: sec, NSEC: nsec,
            "encounter0": e[0], "encounter1": e[1], "encounter2": e[2], "encounter3": e[3],
            "status0": 1 if lost[0] else 0, "status1": 1 if lost[1] else 0,
            "status2": 1 if lost[2] else 0, "status3": 1 if lost[3] else 0}


def _entry(row: int, col: int) -> int:
    return row * 6 + col


#: nav_msgs/Odometry's numbers after the header (the frames and the unmeasured axes'
#: covariances stay): the pose, its x/y/yaw covariance block (both halves of each
#: correlation), the twist and its forward and yaw variances.
ODOMETRY = (("pose.pose.position.x", "d", "x"), ("pose.pose.position.y", "d", "y"),
            ("pose.pose.orientation.z", "d", "qz"), ("pose.pose.orientation.w", "d", "qw"),
            ("twist.twist.linear.x", "d", "v"), ("twist.twist.angular.z", "d", "w")) + tuple(
    ("pose.covariance[{}]".format(_entry(r, c)), "d", name)
    for name, pairs in (("cxx", ((X, X),)), ("cxy", ((X, Y), (Y, X))),
                        ("cxt", ((X, YAW), (YAW, X))), ("cyy", ((Y, Y),)),
                        ("cyt", ((Y, YAW), (YAW, Y))), ("ctt", ((YAW, YAW),)))
    for r, c in pairs) + (
    ("twist.covariance[{}]".format(_entry(X, X)), "d", "cv"),
    ("twist.covariance[{}]".format(_entry(YAW, YAW)), "d", "cw"))


def odometry_fields(stamp: Stamp, seq: bool) -> List[Tuple[str, str, str]]:
    """nav_msgs/Odometry: the header, x, y, yaw's z and w, v, w."""
    return header_fields("header", stamp, seq) + list(ODOMETRY)


def odometry_values(seq: Optional[int], sec: int, nsec: int, st: OdomState,
                    q: Tuple[float, float]) -> Values:
    """``odometry_fields``' values for one pose; ``q``: its yaw's (z, w)."""
    c = st.cov
    return {SEQ: seq, SEC: sec, NSEC: nsec, "x": st.x, "y": st.y, "qz": q[0], "qw": q[1],
            "v": st.v, "w": st.w, "cxx": c.xx, "cxy": c.xy, "cxt": c.xt, "cyy": c.yy,
            "cyt": c.yt, "ctt": c.tt, "cv": st.var_v, "cw": st.var_w}


def transform_fields(stamp: Stamp) -> List[Tuple[str, str, str]]:
    """tf2_msgs/TFMessage of odom -> base: the stamp, x, y, yaw's z and w."""
    t = "transforms[0]"
    return header_fields(t + ".header", stamp, False) + [
        (t + ".transform.translation.x", "d", "x"), (t + ".transform.translation.y", "d", "y"),
        (t + ".transform.rotation.z", "d", "qz"), (t + ".transform.rotation.w", "d", "qw")]


def transform_values(sec: int, nsec: int, st: OdomState, q: Tuple[float, float]) -> Values:
    """``transform_fields``' values for one pose; ``q``: its yaw's (z, w)."""
    return {SEC: sec, NSEC: nsec, "x": st.x, "y": st.y, "qz": q[0], "qw": q[1]}


def joint_fields(stamp: Stamp, seq: bool, count: int) -> List[Tuple[str, str, str]]:
    """sensor_msgs/JointState: the header, each wheel's position (rad) and velocity
    (rad/s)."""
    return (header_fields("header", stamp, seq) +
            [("position[{}]".format(i), "d", "position{}".format(i)) for i in range(count)] +
            [("velocity[{}]".format(i), "d", "velocity{}".format(i)) for i in range(count)])


def joint_values(seq: Optional[int], sec: int, nsec: int, st: OdomState) -> Values:
    """``joint_fields``' values for one pose (four wheels, LF RF LB RB)."""
    p, v = st.wheel_pos, st.wheel_vel
    return {SEQ: seq, SEC: sec, NSEC: nsec,
            "position0": p[0], "position1": p[1], "position2": p[2], "position3": p[3],
            "velocity0": v[0], "velocity1": v[1], "velocity2": v[2], "velocity3": v[3]}
