"""The node's parameters: one table of names, defaults, units and checks.

No ROS here. ``config/mctrl.yaml``, ``config/mctrl.ros2.yaml`` and the parameter
tables of docs/ros1.md and docs/ros2.md list the same names (tests keep them in step).
Positional arguments (the vendor's command line) win over parameters.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, Callable, Dict, List, Sequence, Tuple

from . import chassis, protocol

#: The vendor's package, executable and node name, the same on both generations.
NODE_NAME = "MCtrlNode"


def usage(launcher: str, more: str = "") -> str:
    """The usage line, as ``launcher`` (rosrun, ros2 run) starts the node."""
    return ("usage: {} {} {} [PORT [BAUD [LEFT_DIR [RIGHT_DIR]]]]{}"
            "  (defaults: /dev/ttyUSB0 115200 1 1; DIR: 1 = as commanded, -1 or 0 = inverted)"
            .format(launcher, NODE_NAME, NODE_NAME, " " + more if more else ""))


USAGE = usage("rosrun")
USAGE_ROS2 = usage("ros2 run", "[--ros-args -p NAME:=VALUE ... --params-file FILE]")
POSITIONAL = ("port", "baud", "left_dir", "right_dir")
#: Safe to change while the node runs (ROS 2: ``ros2 param set``); the rest need a restart.
LIVE = ("max_rpm", "cmd_timeout", "max_linear_velocity", "max_angular_velocity",
        "max_linear_acceleration", "max_angular_acceleration")
BATTERY_CHEMISTRIES = ("Li-ion", "LiPo", "LiFe", "LiMn", "NiMH", "NiCd", "unknown")


class UsageError(Exception):
    """A bad command line or parameter: one line for the user, exit status 2."""


Check = Callable[[Any, str], Any]


def direction(value: Any, name: str) -> int:
    """``1`` = as commanded; ``-1`` or ``0`` = inverted (the vendor's two-valued flag)."""
    text = str(value).strip()
    if isinstance(value, bool) or text not in ("1", "-1", "0", "+1"):
        raise UsageError("{} must be 1 (as commanded) or -1/0 (inverted), got {!r}"
                         .format(name.upper(), value))
    return 1 if int(text) == 1 else -1


def baud(value: Any, name: str) -> int:
    try:
        rate = int(str(value).strip())
    except ValueError:
        raise UsageError("BAUD must be a number such as 115200, got {!r}".format(value)) from None
    if rate <= 0:
        raise UsageError("BAUD must be positive, got {!r}".format(value))
    return rate


def _real(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise UsageError("~{} must be a number, got {!r}".format(name, value))
    try:
        num = float(value)
    except (TypeError, ValueError):
        raise UsageError("~{} must be a number, got {!r}".format(name, value)) from None
    if not math.isfinite(num):
        raise UsageError("~{} must be finite, got {!r}".format(name, value))
    return num


def non_negative(value: Any, name: str) -> float:
    num = _real(value, name)
    if num < 0:
        raise UsageError("~{} must be >= 0, got {!r}".format(name, value))
    return num


def positive(value: Any, name: str) -> float:
    num = _real(value, name)
    if num <= 0:
        raise UsageError("~{} must be > 0, got {!r}".format(name, value))
    return num


def rpm_limit(value: Any, name: str) -> int:
    """Whole RPM > 0; above the protocol's 3500 the node warns and uses 3500."""
    return int(positive(value, name))


def percentage(value: Any, name: str) -> float:
    num = _real(value, name)
    if not 0 <= num <= 100:
        raise UsageError("~{} must be within 0..100 %, got {!r}".format(name, value))
    return num


def flag(value: Any, name: str) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in ("true", "1", "yes", "on"):
        return True
    if text in ("false", "0", "no", "off"):
        return False
    raise UsageError("~{} must be true or false, got {!r}".format(name, value))


def text(value: Any, name: str) -> str:
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise UsageError("~{} must be a string, got {!r}".format(name, value))
    return str(value)


def frame_name(value: Any, name: str) -> str:
    out = text(value, name).strip()
    if not out:
        raise UsageError("~{} must not be empty".format(name))
    return out


def one_of(*choices: str) -> Check:
    def check(value: Any, name: str) -> str:
        if value not in choices:
            raise UsageError("~{} must be one of {}, got {!r}".format(
                name, ", ".join(choices), value))
        return str(value)
    return check


def byte_list(value: Any, name: str) -> Tuple[int, ...]:
    if not isinstance(value, (list, tuple)) or not value or not all(
            isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 255 for v in value):
        raise UsageError("~{} must be a list of byte values, got {!r}".format(name, value))
    return tuple(value)


def floats(count: int) -> Check:
    def check(value: Any, name: str) -> Tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or len(value) != count:
            raise UsageError("~{} must be a list of {} numbers, got {!r}".format(
                name, count, value))
        return tuple(non_negative(v, name) for v in value)
    return check


def names(count: int) -> Check:
    def check(value: Any, name: str) -> Tuple[str, ...]:
        if not isinstance(value, (list, tuple)) or len(value) != count or not all(
                isinstance(v, str) and v for v in value):
            raise UsageError("~{} must be a list of {} names, got {!r}".format(
                name, count, value))
        return tuple(value)
    return check


def param(default: Any, check: Check, unit: str, doc: str) -> Any:
    """A Settings field: its default, its check, its unit and one line for the docs."""
    if isinstance(default, (list, tuple)):
        return field(default_factory=lambda: tuple(default),
                     metadata={"check": check, "unit": unit, "doc": doc})
    return field(default=default, metadata={"check": check, "unit": unit, "doc": doc})


@dataclass(frozen=True)
class Settings:
    """Every parameter of the node, checked. Field order is the YAML's order."""

    # serial link and vendor arguments
    port: str = param("/dev/ttyUSB0", frame_name, "", "serial port of the controller")
    baud: int = param(protocol.BAUD_DEFAULT, baud, "baud", "baud rate, 8N1")
    left_dir: int = param(1, direction, "", "1 = left side as commanded, -1 (or 0) = inverted")
    right_dir: int = param(1, direction, "", "1 = right side as commanded, -1 (or 0) = inverted")
    swap_sides: bool = param(False, flag, "", "true: address 100 drives the right side "
                             "(mctrl-tool commission finds it; CtrlCmd stays raw)")
    feedback_length_bytes: Tuple[int, ...] = param(
        sorted(protocol.FEEDBACK_LENGTH_BYTES), byte_list, "",
        "feedback length bytes accepted (the manual says 0x2D = 45, its table implies 49)")
    # commands
    rate: float = param(chassis.KEEPALIVE_RATE, positive, "Hz",
                        "keepalive: control frames per second, always")
    cmd_timeout: float = param(0.5, non_negative, "s",
                               "no command for this long: both sides to 0 RPM; 0 = off")
    max_rpm: int = param(protocol.RPM_MAX, rpm_limit, "RPM",
                         "motor RPM limit of both sources (protocol limit 3500)")
    front_bumper: bool = param(True, flag, "", "enable the controller's front bumper sensor")
    rear_bumper: bool = param(True, flag, "", "enable the controller's rear bumper sensor")
    idle_mode: str = param("brake", one_of("brake", "free"), "",
                           "a side at 0 RPM: brake (motor state Stop) or free (coast)")
    stall_rpm: int = param(300, rpm_limit, "RPM", "stall rule: a side commanded at least this "
                           "fast (motor RPM) is watched")
    stall_timeout: float = param(1.0, non_negative, "s", "a wheel below a quarter of its "
                                 "side's command this long: stop until zero or clear_fault; "
                                 "0 = off")
    # chassis geometry (docs/protocol.md section 6)
    wheel_diameter: float = param(chassis.WHEEL_DIAMETER, positive, "m", "wheel diameter")
    gear_ratio: float = param(chassis.GEAR_RATIO, positive, "",
                              "gearbox ratio, motor turns per wheel turn")
    wheel_separation: float = param(chassis.WHEEL_SEPARATION, positive, "m",
                                    "distance between left and right wheels: MEASURE IT")
    wheel_separation_multiplier: float = param(
        chassis.WHEEL_SEPARATION_MULTIPLIER, positive, "",
        "skid-steer slip correction of the separation")
    left_wheel_radius_multiplier: float = param(
        1.0, positive, "", "left wheels' radius correction (UMBmark: mctrl-tool calibrate)")
    right_wheel_radius_multiplier: float = param(
        1.0, positive, "", "right wheels' radius correction (UMBmark: mctrl-tool calibrate)")
    mm_per_count: float = param(chassis.MM_PER_COUNT, positive, "mm",
                                "wheel travel per encoder count")
    # the model's shape (robot_description, docs/description.md); odometry needs none
    wheelbase: float = param(chassis.WHEELBASE, positive, "m",
                             "front axle to rear axle: MEASURE IT")
    wheel_width: float = param(chassis.WHEEL_WIDTH, positive, "m", "tyre width: MEASURE IT")
    body_length: float = param(chassis.BODY_LENGTH, positive, "m", "body length: MEASURE IT")
    body_width: float = param(chassis.BODY_WIDTH, positive, "m", "body width: MEASURE IT")
    body_height: float = param(chassis.BODY_HEIGHT, positive, "m",
                               "body height from the axles up: MEASURE IT")
    # cmd_vel limits (0 = no limit); they keep the commanded arc
    max_linear_velocity: float = param(1.2, non_negative, "m/s", "cmd_vel linear limit")
    max_angular_velocity: float = param(2.5, non_negative, "rad/s", "cmd_vel angular limit")
    max_linear_acceleration: float = param(1.0, non_negative, "m/s^2", "cmd_vel linear ramp")
    max_angular_acceleration: float = param(4.0, non_negative, "rad/s^2", "cmd_vel angular ramp")
    # state out
    frame_id: str = param("base_link", frame_name, "", "header.frame_id of DriverEncounterS")
    odom_frame: str = param("odom", frame_name, "", "frame of odom and parent of the TF")
    base_frame: str = param("base_link", frame_name, "", "child frame of odom and the TF")
    publish_odom: bool = param(True, flag, "", "publish odom (false: diff_drive_controller "
                               "or an EKF owns odometry)")
    publish_tf: bool = param(True, flag, "", "broadcast odom -> base_link (false: an EKF owns TF)")
    pose_covariance_diagonal: Tuple[float, ...] = param(
        [0.001, 0.001, 1e6, 1e6, 1e6, 0.01], floats(6), "",
        "pose covariance diagonal x y z roll pitch yaw; odom uses its z roll pitch only")
    twist_covariance_diagonal: Tuple[float, ...] = param(
        [0.001, 0.001, 1e6, 1e6, 1e6, 0.01], floats(6), "",
        "twist covariance diagonal x y z roll pitch yaw; odom uses its z roll pitch only")
    odom_travel_variance: float = param(
        0.004, non_negative, "m^2/m", "odom's random error: each side's travel variance per "
        "metre it travels (uncalibrated: mctrl-tool calibrate --noise)")
    odom_turn_variance: float = param(
        0.03, non_negative, "rad^2/rad", "odom's random error: the heading's variance per "
        "radian turned (uncalibrated: mctrl-tool calibrate --noise)")
    joint_names: Tuple[str, ...] = param(
        ["front_left_wheel_joint", "front_right_wheel_joint", "rear_left_wheel_joint",
         "rear_right_wheel_joint"], names(4), "", "joint_states names: LF RF LB RB")
    status_period: float = param(1.0, positive, "s",
                                 "period of battery, temperature and humidity messages")
    battery_design_capacity: float = param(20.0, positive, "Ah", "battery design capacity")
    battery_chemistry: str = param("Li-ion", one_of(*BATTERY_CHEMISTRIES), "",
                                   "battery technology for BatteryState")
    battery_warn_percentage: float = param(30.0, percentage, "%", "diagnostics WARN below this")
    battery_error_percentage: float = param(15.0, percentage, "%", "diagnostics ERROR below this")
    feedback_timeout: float = param(0.5, positive, "s",
                                    "no valid feedback for this long with the port open: ERROR")
    diagnostic_period: float = param(1.0, positive, "s", "period of /diagnostics")
    # field records
    capture: str = param("", text, "", "record every byte both ways to this file "
                         "(docs/capture.md); empty = off")
    capture_max_mb: float = param(64.0, positive, "MiB", "size cap of the capture file")


PARAM_NAMES: Tuple[str, ...] = tuple(f.name for f in fields(Settings))


def defaults() -> Dict[str, Any]:
    """Every parameter's default, by name."""
    return {f.name: getattr(Settings(), f.name) for f in fields(Settings)}


def describe() -> List[Tuple[str, Any, str, str]]:
    """(name, default, unit, doc) for every parameter, in order."""
    d = Settings()
    return [(f.name, getattr(d, f.name), f.metadata["unit"], f.metadata["doc"])
            for f in fields(Settings)]


def positional(argv: Sequence[str]) -> Dict[str, Any]:
    """The vendor's positional arguments (after rospy.myargv) as parameter overrides."""
    args = list(argv[1:])
    if len(args) > len(POSITIONAL):
        raise UsageError("too many arguments: {}".format(" ".join(args)))
    for a in args:
        if a.startswith("-") and a not in ("-1", "-0"):
            raise UsageError("unknown option {!r}".format(a))
    return dict(zip(POSITIONAL, args))


def early_port(get: Callable[[str], Any]) -> Tuple[str, int]:
    """The port and baud a node claims before it exists, ``get(name)`` giving each raw
    value where the start finds it first; only these two are checked then (the rest
    once, with the node's parameters)."""
    return frame_name(get("port"), "port"), baud(get("baud"), "baud")


def make_settings(params: Dict[str, Any], args: Dict[str, Any]) -> Settings:
    """Check and merge private parameters and positional arguments (which win)."""
    values: Dict[str, Any] = {}
    for f in fields(Settings):
        if f.name in args:
            raw = args[f.name]
        elif f.name in params:
            raw = params[f.name]
        else:
            continue
        values[f.name] = f.metadata["check"](raw, f.name)
    s = Settings(**values)
    if s.battery_error_percentage > s.battery_warn_percentage:
        raise UsageError("~battery_error_percentage must not exceed ~battery_warn_percentage")
    return s


def unknown(params: Dict[str, Any]) -> List[str]:
    """Private parameters that nothing here reads: typos, most likely."""
    return sorted(k for k in params if k not in PARAM_NAMES)
