"""The emulated chassis as it really is: a truth of its own, not the node's settings.

No ROS here. Every default is the manual's figure (what the node assumes), so an
emulator made without a truth agrees with the node; a truth that differs is a "wrong"
chassis for the commissioning and calibration tools to find out
(docs/commissioning.md). ``load_truth`` reads one from a YAML file of these names
(``mctrl-sim --truth FILE``).

Wheels are named as the feedback frame names its encoders (LF RF LB RB): fields LF and
LB are the wheels of address 100, RF and RB those of 101, wherever they sit on the
robot (with ``swap_sides`` address 100's wheels are on the right).
"""
from __future__ import annotations

import math
import threading
from dataclasses import dataclass, fields, replace
from typing import Any, Callable, Dict, Optional, Tuple

from ..core import chassis, protocol

#: Feedback frames per second: the manual does not say; 20 Hz is what the emulator sends.
FEEDBACK_RATE = 20.0
#: Motor acceleration toward a commanded speed, and braked deceleration (RPM/s).
ACCEL_RPM_S = 6000.0
#: Deceleration when coasting (motor state Free), RPM/s.
COAST_RPM_S = 1500.0
ADDRESSES = (chassis.ADDR_LEFT, chassis.ADDR_RIGHT)
#: True poses per second on ``mctrl-sim --pose-topic``: a motion-capture system's order.
POSE_RATE = 50.0
#: Their frames: the world the reference measures in, and the robot.
POSE_FRAME = "map"
POSE_CHILD_FRAME = "truth"


class TruthError(ValueError):
    """A truth file or value that cannot be used: one line for the user."""


@dataclass(frozen=True)
class Truth:
    """What the emulated chassis really is and does (units in the comments)."""

    gear_ratio: float = chassis.GEAR_RATIO          # motor turns per wheel turn
    #: The nominal wheel diameter, m: what ``mm_per_count`` refers to.
    wheel_diameter: float = chassis.WHEEL_DIAMETER
    #: The real tyres, m (0: the nominal diameter); they change the travel, not the counts.
    left_wheel_diameter: float = 0.0
    right_wheel_diameter: float = 0.0
    #: Travel of a nominal wheel per count, mm, per wheel LF RF LB RB.
    mm_per_count: Tuple[float, ...] = (chassis.MM_PER_COUNT,) * 4
    track: float = chassis.WHEEL_SEPARATION         # m, between the wheels' centres
    #: Skid-steer slip: the yaw rate is (v_r - v_l) / (skid * track).
    skid: float = 1.0
    swap_sides: bool = False                        # address 100 drives the right side
    inverted_motors: Tuple[int, ...] = ()           # addresses that turn backward
    inverted_encoders: Tuple[str, ...] = ()         # wheels that count against their motor
    blocked_wheels: Tuple[str, ...] = ()            # commanded, they do not turn
    feedback_rate: float = FEEDBACK_RATE            # Hz
    length_byte: int = protocol.FEEDBACK_LENGTH_DEFAULT
    watchdog: float = chassis.CONTROLLER_WATCHDOG   # s without a control frame: stop
    accel: float = ACCEL_RPM_S                      # RPM/s, and braked deceleration
    coast: float = COAST_RPM_S                      # RPM/s when coasting
    deadband: float = 0.0                           # RPM: a command below it does not turn
    top_rpm: float = float(protocol.RPM_MAX)        # RPM the motors reach at most
    #: The floor's random errors: each side's ground travel errs from its wheels' by a
    #: random walk of this variance per metre (m^2/m), the heading by one per radian
    #: turned (rad^2/rad); drawn from ``floor_seed``.
    floor_travel_variance: float = 0.0
    floor_turn_variance: float = 0.0
    floor_seed: int = 1
    #: The USB serial adapter's latency timer, s (an FTDI's default: 0.016): the bytes
    #: it holds are delivered together when it runs out; 0: at once.
    adapter_latency: float = 0.0
    #: The line's speed between the controller and the adapter, baud: a frame's bytes
    #: take their time on it (0: none, the bytes are there at once).
    line_baud: int = 0
    #: The controller's crystal against the host's clock, parts per million (its frames
    #: come that much slower).
    clock_ppm: float = 0.0

    def __post_init__(self) -> None:
        check(self)

    def diameter(self, side: int) -> float:
        """The real diameter of the physical side (0 left, 1 right), m."""
        given = (self.left_wheel_diameter, self.right_wheel_diameter)[side]
        return given or self.wheel_diameter

    def counts_per_motor_rev(self, wheel: int) -> float:
        """Encoder counts per motor turn of wheel ``wheel`` (LF RF LB RB)."""
        # Stated here again on purpose: the emulated chassis' physics must not share the
        # driver's formula (kinematics.gear_ratio_from), or a wrong one would pass.
        return (math.pi * self.wheel_diameter * 1000.0
                / (self.gear_ratio * self.mm_per_count[wheel]))

    def physical_side(self, wheel: int) -> int:
        """0 (left) or 1 (right): where wheel ``wheel`` (a frame field) sits."""
        side = wheel % 2
        return 1 - side if self.swap_sides else side

    def motor_sign(self, address_side: int) -> int:
        """+1 when a positive command turns address 100 (0) or 101 (1) forward."""
        return -1 if ADDRESSES[address_side] in self.inverted_motors else 1

    def encoder_sign(self, wheel: int) -> int:
        return -1 if chassis.WHEELS[wheel] in self.inverted_encoders else 1


def check(t: Truth) -> None:
    """TruthError naming the first value that cannot be a chassis."""
    positive = ("gear_ratio", "wheel_diameter", "track", "skid", "feedback_rate", "watchdog",
                "accel", "coast", "top_rpm")
    for name in positive:
        if not getattr(t, name) > 0:
            raise TruthError("truth: {} must be > 0, got {!r}".format(name, getattr(t, name)))
    if len(t.mm_per_count) != 4 or not all(v > 0 for v in t.mm_per_count):
        raise TruthError("truth: mm_per_count must be one number > 0 or four (LF RF LB RB)")
    if t.left_wheel_diameter < 0 or t.right_wheel_diameter < 0 or t.deadband < 0:
        raise TruthError("truth: diameters and deadband must be >= 0")
    for name in ("floor_travel_variance", "floor_turn_variance", "adapter_latency", "line_baud"):
        if getattr(t, name) < 0:
            raise TruthError("truth: {} must be >= 0, got {!r}".format(name, getattr(t, name)))
    for wheel in t.inverted_encoders + t.blocked_wheels:
        if wheel not in chassis.WHEELS:
            raise TruthError("truth: wheel {!r} is none of {}".format(
                wheel, " ".join(chassis.WHEELS)))
    for addr in t.inverted_motors:
        if addr not in ADDRESSES:
            raise TruthError("truth: inverted_motors takes 100 and 101, got {!r}".format(addr))


#: The manual's chassis: what an emulator made without a truth is.
MANUAL = Truth()


def _tuple(value: Any) -> Tuple[Any, ...]:
    return tuple(value) if isinstance(value, (list, tuple)) else (value,)


def make_truth(values: Dict[str, Any], base: Truth = MANUAL) -> Truth:
    """``base`` with ``values`` (names of ``Truth``, as a YAML file gives them) over it."""
    known = {f.name: f for f in fields(Truth)}
    out: Dict[str, Any] = {}
    for name, value in values.items():
        if name not in known:
            raise TruthError("truth: unknown name {!r} (one of {})".format(
                name, ", ".join(known)))
        default = getattr(MANUAL, name)
        try:
            if name == "mm_per_count":
                value = tuple(float(v) for v in _tuple(value)) * (4 if not isinstance(
                    value, (list, tuple)) else 1)
            elif isinstance(default, tuple):
                value = _tuple(value)
            elif isinstance(default, bool):
                value = bool(value)
            else:
                value = type(default)(value)
        except (TypeError, ValueError) as err:
            raise TruthError("truth: {} {!r}: {}".format(name, value, err)) from err
        out[name] = value
    return replace(base, **out)


def load_truth(path: str) -> Truth:
    """The truth a YAML file states (a mapping of ``Truth``'s names)."""
    import yaml
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.safe_load(f) or {}
    except OSError as err:
        raise TruthError("cannot read {}: {}".format(path, err.strerror or err)) from err
    except yaml.YAMLError as err:
        raise TruthError("{} is not YAML: {}".format(path, err)) from err
    if not isinstance(data, dict):
        raise TruthError("{}: expected a mapping of names to values".format(path))
    return make_truth(data)


#: Every name a truth file may hold, for --help and the docs.
NAMES = tuple(f.name for f in fields(Truth))


def pose_message(msg: Any, pose: Any) -> Any:
    """``msg`` (a nav_msgs/Odometry of either generation) holding the planar ``pose``."""
    msg.header.frame_id = POSE_FRAME
    msg.child_frame_id = POSE_CHILD_FRAME
    p = msg.pose.pose
    p.position.x, p.position.y = pose.x, pose.y
    p.orientation.z, p.orientation.w = math.sin(pose.theta / 2.0), math.cos(pose.theta / 2.0)
    return msg


class PoseThread:
    """Calls ``publish()`` ``POSE_RATE`` times a second from a thread of its own until
    ``stop()``; each generation's ``truth_pose`` hands in its publishing."""

    def __init__(self, publish: Callable[[], None], done: Callable[[], None]) -> None:
        self._publish = publish
        self._done = done
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> "PoseThread":
        self._thread = threading.Thread(target=self._run, name="mctrl-truth-pose", daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.wait(1.0 / POSE_RATE):
            self._publish()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None
        self._done()
