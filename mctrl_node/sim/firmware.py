"""The emulated controller's firmware: motors, encoders, watchdog and reported state.

No I/O and no ROS: ``receive`` takes decoded control frames, ``advance`` moves time on,
``feedback`` says what the next feedback frame reports. The behaviour follows
``docs/protocol.md``: each side ramps toward its commanded motor RPM (braked or
coasting when not running), the four encoders count mm of wheel travel, and the chassis
stops by itself when no valid control frame came for the watchdog time.
"""
from __future__ import annotations

import math
from typing import List, NamedTuple, Optional, Tuple

from ..core import chassis, protocol
from ..core.kinematics import Geometry

#: Motor acceleration toward a commanded speed, and braked deceleration (RPM/s).
ACCEL_RPM_S = 6000.0
#: Deceleration when coasting (motor state Free), RPM/s.
COAST_RPM_S = 1500.0
#: Fields of the feedback frame that tests and tools may set, with their start values.
REPORTED_DEFAULTS = {"soc": 87, "voltage_raw": 392, "current_raw": -150, "cycles": 12,
                     "obstacle": 0, "comm1": 0, "comm2": 0, "temperature": 24,
                     "humidity": 45, "length_byte": protocol.FEEDBACK_LENGTH_DEFAULT}


class Pose(NamedTuple):
    """The emulated chassis' true planar pose (m, m, rad), for odometry tests."""

    x: float
    y: float
    theta: float


class Firmware:
    """What the F407 does with the commands it receives, step by step in time."""

    def __init__(self, *, geometry: Geometry = Geometry(), accel: float = ACCEL_RPM_S,
                 coast: float = COAST_RPM_S, watchdog: float = chassis.CONTROLLER_WATCHDOG,
                 encoders: Tuple[int, int, int, int] = (0, 0, 0, 0),
                 length_byte: int = protocol.FEEDBACK_LENGTH_DEFAULT) -> None:
        self.geometry = geometry
        self.accel = accel
        self.coast = coast
        self.watchdog = watchdog
        self.command: Optional[protocol.Command] = None
        self.last_command_time: Optional[float] = None
        self.watchdog_trips = 0
        self.rpm = [0.0, 0.0]               # actual motor RPM, left and right
        self.travel_mm = [float(e) * geometry.mm_per_count for e in encoders]   # LF RF LB RB
        self.pose = Pose(0.0, 0.0, 0.0)
        self._last_step: Optional[float] = None
        for name, value in REPORTED_DEFAULTS.items():
            setattr(self, name, value)
        self.length_byte = length_byte

    # --- reported state ----------------------------------------------------------------
    def set_reported(self, **fields: int) -> None:
        """Set what the feedback frames report: any name of ``REPORTED_DEFAULTS``."""
        for name, value in fields.items():
            if name not in REPORTED_DEFAULTS:
                raise AttributeError("no reported field {!r} (one of {})".format(
                    name, ", ".join(REPORTED_DEFAULTS)))
            setattr(self, name, value)

    def set_rc(self, active: bool) -> None:
        """The hobby RC transmitter takes (True) or gives back (False) control."""
        comm1 = self.comm1   # type: ignore[has-type]
        self.comm1 = (comm1 | protocol.COMM1_RC) if active else (comm1 & ~protocol.COMM1_RC)

    @property
    def encoders(self) -> Tuple[int, int, int, int]:
        """The counts the next feedback frame reports (mod 2^32)."""
        m = self.geometry.mm_per_count
        return tuple(int(round(v / m)) % protocol.ENCODER_MODULUS  # type: ignore[return-value]
                     for v in self.travel_mm)

    def feedback(self) -> protocol.Feedback:
        """The feedback frame for the current state."""
        values = {name: getattr(self, name) for name in REPORTED_DEFAULTS}
        return protocol.make_feedback(self.encoders, **values)

    # --- behaviour ---------------------------------------------------------------------
    def receive(self, command: protocol.Command, now: float) -> None:
        """A valid control frame arrived at ``now``: it drives from now on."""
        self.advance(now)
        self.command = command
        self.last_command_time = now

    def advance(self, now: float) -> None:
        """Advance motors, encoders and the true pose to ``now``."""
        last = self._last_step
        self._last_step = now
        if last is None or now <= last:
            return
        dt = now - last
        self._check_watchdog(now)
        targets, rates = self._targets()
        geo = self.geometry
        mm_per_rev = math.pi * geo.wheel_diameter * 1000.0
        travel: List[float] = []
        for side in (0, 1):
            old = self.rpm[side]
            step = rates[side] * dt
            new = min(old + step, targets[side]) if targets[side] > old \
                else max(old - step, targets[side])
            self.rpm[side] = new
            travel.append((old + new) / 2.0 / geo.gear_ratio / 60.0 * mm_per_rev * dt)
        self._move(travel[0], travel[1])

    def _check_watchdog(self, now: float) -> None:
        last = self.last_command_time
        if self.command is not None and last is not None and now - last > self.watchdog:
            self.command = None
            self.watchdog_trips += 1

    def _targets(self) -> Tuple[List[float], List[float]]:
        """Target RPM and the rate of change toward it, per side."""
        targets = [0.0, 0.0]
        rates = [self.accel, self.accel]
        cmd = self.command
        if cmd is not None:
            for side, (state, rpm) in enumerate(((cmd.left_state, cmd.left_rpm),
                                                  (cmd.right_state, cmd.right_rpm))):
                if state == protocol.MOTOR_RUN:
                    targets[side] = float(rpm)
                elif state == protocol.MOTOR_FREE:
                    rates[side] = self.coast
        return targets, rates

    def _move(self, dl: float, dr: float) -> None:
        """Both wheels of a side travel ``dl`` / ``dr`` mm: encoders and the true pose."""
        self.travel_mm[0] += dl
        self.travel_mm[2] += dl
        self.travel_mm[1] += dr
        self.travel_mm[3] += dr
        ds = (dl + dr) / 2000.0
        dth = (dr - dl) / 1000.0 / self.geometry.wheel_separation
        x, y, th = self.pose
        mid = th + dth / 2.0
        self.pose = Pose(x + ds * math.cos(mid), y + ds * math.sin(mid), th + dth)
