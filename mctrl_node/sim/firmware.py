"""The emulated controller's firmware: motors, encoders, watchdog and reported state.

No I/O and no ROS: ``receive`` takes decoded control frames, ``advance`` moves time on,
``feedback`` says what the next feedback frame reports. The behaviour follows
``docs/protocol.md`` and the chassis' ``Truth`` (``truth.py``: what the robot really is,
which may differ from the node's settings): each address' motors ramp toward the
commanded RPM (braked or coasting when not running; not at all below the deadband; no
faster than the top speed), each encoder counts its motor's turns in the command's
sense, each wheel rolls the robot by its real diameter, the yaw slips by the skid
factor, and the chassis stops by itself when no valid control frame came for the
watchdog time.
"""
from __future__ import annotations

import math
import random
from typing import List, NamedTuple, Optional, Tuple

from ..core import chassis, protocol
from .truth import ACCEL_RPM_S, COAST_RPM_S, MANUAL, Truth

__all__ = ["ACCEL_RPM_S", "COAST_RPM_S", "Firmware", "Pose", "REPORTED_DEFAULTS"]

#: Fields of the feedback frame that tests and tools may set, with their start values.
REPORTED_DEFAULTS = {"soc": 87, "voltage_raw": 392, "current_raw": -150, "cycles": 12,
                     "obstacle": 0, "comm1": 0, "comm2": 0, "temperature": 24,
                     "humidity": 45, "length_byte": protocol.FEEDBACK_LENGTH_DEFAULT}


class Pose(NamedTuple):
    """The emulated chassis' true planar pose (m, m, rad), for odometry tests."""

    x: float
    y: float
    theta: float


class Floor:
    """The floor's random errors: each side's ground travel and the heading err by
    random walks of the truth's variances (per metre, per radian). One draw per
    ``STEP`` of travel (or of turn), from a stream of its own, so that a seed makes the
    same errors for the same path whatever the emulator's ticks."""

    STEP = 0.001          # m of a side's travel, rad of turn, per draw

    def __init__(self, travel: float, turn: float, seed: int) -> None:
        self.rough = bool(travel or turn)
        self._sigma = (math.sqrt(travel * self.STEP),) * 2 + (math.sqrt(turn * self.STEP),)
        self._streams = [random.Random(seed * 3 + k) for k in range(3)]
        self._left_over = [0.0, 0.0, 0.0]

    def _walk(self, k: int, amount: float) -> float:
        self._left_over[k] += abs(amount)
        steps = int(self._left_over[k] / self.STEP)
        self._left_over[k] -= steps * self.STEP
        gauss, sigma = self._streams[k].gauss, self._sigma[k]
        return sum(gauss(0.0, sigma) for _ in range(steps)) if sigma else 0.0

    def travel(self, side: int, d: float) -> float:
        """The error of the physical side's (0 left) ground travel ``d`` m, m."""
        return self._walk(side, d)

    def turn(self, dth: float) -> float:
        """The heading's own error in a turn of ``dth`` rad, rad."""
        return self._walk(2, dth)


class Firmware:
    """What the F407 does with the commands it receives, step by step in time."""

    def __init__(self, truth: Truth = MANUAL,
                 encoders: Tuple[int, int, int, int] = (0, 0, 0, 0)) -> None:
        self.truth = truth
        self.watchdog = truth.watchdog
        self.command: Optional[protocol.Command] = None
        self.last_command_time: Optional[float] = None
        self.watchdog_trips = 0
        #: Actual motor RPM of address 100 and 101, in the command's sense.
        self.rpm = [0.0, 0.0]
        #: Encoder counts, unrounded, LF RF LB RB (set them to start elsewhere).
        self.counts = [float(e) for e in encoders]
        self.pose = Pose(0.0, 0.0, 0.0)
        self.floor = Floor(truth.floor_travel_variance, truth.floor_turn_variance,
                           truth.floor_seed)
        self._last_step: Optional[float] = None
        for name, value in REPORTED_DEFAULTS.items():
            setattr(self, name, value)
        self.length_byte = truth.length_byte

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
        return tuple(int(round(v)) % protocol.ENCODER_MODULUS  # type: ignore[return-value]
                     for v in self.counts)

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
        if last is not None and now <= last:
            return                      # time never runs back: already there
        self._last_step = now
        if last is None:
            return
        dt = now - last
        self._check_watchdog(now)
        targets, rates = self._targets()
        revs: List[float] = []          # motor turns of each address in this step
        for side in (0, 1):
            old = self.rpm[side]
            step = rates[side] * dt
            new = min(old + step, targets[side]) if targets[side] > old \
                else max(old - step, targets[side])
            self.rpm[side] = new
            revs.append((old + new) / 2.0 / 60.0 * dt)
        self._move(revs)

    def _check_watchdog(self, now: float) -> None:
        last = self.last_command_time
        if self.command is not None and last is not None and now - last > self.watchdog:
            self.command = None
            self.watchdog_trips += 1

    def _targets(self) -> Tuple[List[float], List[float]]:
        """Target RPM and the rate of change toward it, per address."""
        truth = self.truth
        targets = [0.0, 0.0]
        rates = [truth.accel, truth.accel]
        cmd = self.command
        if cmd is not None:
            for side, (state, rpm) in enumerate(((cmd.left_state, cmd.left_rpm),
                                                  (cmd.right_state, cmd.right_rpm))):
                if state == protocol.MOTOR_RUN and abs(rpm) >= truth.deadband:
                    targets[side] = max(-truth.top_rpm, min(truth.top_rpm, float(rpm)))
                elif state == protocol.MOTOR_FREE:
                    rates[side] = truth.coast
        return targets, rates

    def _move(self, revs: List[float]) -> None:
        """Each address' motors turned ``revs``: the encoders count, the wheels roll
        (a blocked one neither), and the robot moves by its sides' mean travel."""
        truth = self.truth
        travel = [0.0, 0.0]             # m, per physical side, the sum of its two wheels
        for wheel in range(4):
            if chassis.WHEELS[wheel] in truth.blocked_wheels:
                continue
            turns = revs[wheel % 2]
            self.counts[wheel] += turns * truth.counts_per_motor_rev(wheel) \
                * truth.encoder_sign(wheel)
            side = truth.physical_side(wheel)
            travel[side] += (turns * truth.motor_sign(wheel % 2) / truth.gear_ratio
                             * math.pi * truth.diameter(side))
        dl, dr = travel[0] / 2.0, travel[1] / 2.0
        dth = (dr - dl) / (truth.skid * truth.track)
        if self.floor.rough:        # the wheels' turn draws the turn's error, not the slip
            slip = self.floor.turn(dth)
            dl, dr = dl + self.floor.travel(0, dl), dr + self.floor.travel(1, dr)
            dth = (dr - dl) / (truth.skid * truth.track) + slip
        ds = (dl + dr) / 2.0
        x, y, th = self.pose
        mid = th + dth / 2.0
        self.pose = Pose(x + ds * math.cos(mid), y + ds * math.sin(mid), th + dth)
