"""``mctrl-tool commission PORT``: measure a new chassis on blocks, wheels in the air.

No ROS here. In order: the feedback (rate, length byte, checksum errors) with the wheels
still; then, after the person says the wheels are off the ground, each address alone
(which encoders follow it and their signs, counts per motor turn, the step response,
and, by eye, which side it drives and whether forward); each side's top speed and
deadband; the controller's watchdog. Every move is capped at ``--max-rpm`` and a few
seconds; every way out ends in a stop frame (``session.Session``). docs/commissioning.md
says what each number means.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Tuple

from ..core import chassis, kinematics
from . import measure
from .report import Report
from .session import Aborted, Asker, Session

#: After a step, the speed counts as steady this much later (s); then measured this long.
SETTLE = 0.8
WINDOW = 1.0
#: A step's record for the report starts this long before its command (s): at rest.
BEFORE = 0.2
#: A move's cap (s); while the person looks at a turning side, this long at most.
MOVE = 4.0
LOOK = 20.0
#: Feedback listened to with the wheels still (s).
LISTEN = 2.0
#: Deadband search: a probe's length, the part of it judged, and the resolution (RPM).
PROBE = 0.6
JUDGED = 0.3
DEADBAND_STEP = 5.0
#: A probe moved when its wheels made this share of the counts expected (and >= 2).
MOVED = 0.3
#: The controller's watchdog is given up on after this long without a frame (s).
WATCHDOG_MAX = 3.0
#: Four wheels agree when their counts per motor turn are within this share.
WHEELS_AGREE = 0.01
#: A side reaches the command when within this share of it.
REACHED = 0.97
#: The wheels of each address in the node's reading of the frame: LF LB, RF RB.
EXPECTED = [list(wheels) for wheels in chassis.WHEELS_OF]
ADDRESSES = (chassis.ADDR_LEFT, chassis.ADDR_RIGHT)
SIDES = chassis.SIDE_NAMES
#: The manual's watchdog, for the note.
MANUAL_WATCHDOG = chassis.CONTROLLER_WATCHDOG


def both(side: int, rpm: float) -> Tuple[int, int]:
    """Address 100's and 101's RPM with only ``side`` (0: 100, 1: 101) at ``rpm``."""
    return (int(round(rpm)), 0) if side == 0 else (0, int(round(rpm)))


def listen(session: Session, asker: Asker, report: Report) -> None:
    """The feedback with the wheels still: rate, length bytes, checksum errors."""
    t0 = session.clock()
    session.wait(LISTEN)
    got = session.since(t0)
    if len(got) < 3:
        raise Aborted("no feedback from the controller in {:.0f} s: check the power, "
                      "the cable and --baud".format(LISTEN))
    hz = measure.rate(got)
    stats = session.link.parser.stats
    report.measured.update(feedback_hz=round(hz, 2), checksum_errors=stats.checksum_errors)
    lengths = sorted({s.length_byte for s in got})
    report.params["feedback_length_bytes"] = lengths
    refused = [b for b in lengths if b not in report.settings.feedback_length_bytes]
    if refused:
        report.differences.append(
            "feedback_length_bytes: the controller sends {}, the node accepts {}".format(
                lengths, list(report.settings.feedback_length_bytes)))
    if stats.checksum_errors > 0.01 * max(stats.frames, 1):
        report.problem("{} checksum errors in {} frames: check the cable, its ground "
                       "and its length".format(stats.checksum_errors, stats.frames))
    asker.say("feedback: {:.1f} frames/s, length byte {}".format(
        hz, ", ".join("0x{:02X}".format(b) for b in lengths)))


class Commission:
    """The automatic procedure; findings go into ``report``."""

    def __init__(self, session: Session, asker: Asker, report: Report, max_rpm: int,
                 look: bool = True) -> None:
        self.session = session
        self.asker = asker
        self.report = report
        self.s = report.settings
        self.max_rpm = max_rpm
        self.cruise = max(10, max_rpm // 2)
        self.look = look
        self.follow: List[List[int]] = [[], []]
        self.cpr: Dict[int, float] = {}
        self.physical = [1, 0] if report.settings.swap_sides else [0, 1]
        self.measured: Dict[str, Dict[str, float]] = {
            key: {} for key in ("deadband_rpm", "max_rpm", "step_s")}
        #: Each address's step, as the report draws it (``run_figures.step_response``).
        self.steps: Dict[str, Dict[str, Any]] = {}

    def run(self, confirmed: bool) -> None:
        listen(self.session, self.asker, self.report)
        if not confirmed and not self.asker.yes(
                "The wheels will turn (at most {} motor RPM, a few seconds each): is the "
                "robot on blocks with all four wheels off the ground?".format(self.max_rpm)):
            raise Aborted("not on blocks: nothing moved")
        for side in (0, 1):
            self.wiring(side)
        self.conclude_wiring()
        for side in (0, 1):
            if self.follow[side]:
                self.top(side)
                self.deadband(side)
        self.conclude_top()
        self.watchdog()
        for key, per_address in self.measured.items():   # by the physical side's name
            self.report.measured[key] = self.by_side(per_address)
        self.report.data["step"] = self.by_side(self.steps)

    def by_side(self, per_address: Dict[str, Any]) -> Dict[str, Any]:
        """Values kept per address (``"0"``: 100) under their physical side's name."""
        named = {SIDES[self.physical[int(a)]]: v for a, v in per_address.items()}
        return {side: named[side] for side in SIDES if side in named}

    # --- the steps -------------------------------------------------------------------
    def steady(self, a100: int, a101: int, limit: float) -> List[float]:
        """Drive, wait until steady, and return each wheel's count speed (counts/s)."""
        t0 = self.session.clock()
        self.session.drive(a100, a101, limit)
        self.session.wait(SETTLE + WINDOW)
        return measure.slopes(self.session.since(t0 + SETTLE))[0]

    def wiring(self, side: int) -> None:
        addr = ADDRESSES[side]
        t0 = self.session.clock()
        speeds = self.steady(*both(side, self.cruise), limit=LOOK if self.look else MOVE)
        fastest = max(abs(v) for v in speeds)
        moving = [w for w in range(4) if abs(speeds[w]) > 0.2 * fastest and abs(speeds[w]) > 2]
        self.follow[side] = moving
        if not moving:
            self.report.problem("address {}: no encoder counted at {} RPM: a blocked wheel, a "
                                "motor driver off, or a deadband above it?".format(
                                    addr, self.cruise))
        for w in moving:
            self.cpr[w] = abs(speeds[w]) * 60.0 / self.cruise
            if speeds[w] < 0:
                self.report.problem("encoder {} counts backward when address {} is commanded "
                                    "forward: swap that encoder's A and B wires (no parameter "
                                    "corrects one wheel)".format(chassis.WHEELS[w], addr))
        if moving:
            steady = sum(abs(speeds[w]) for w in moving) / len(moving)
            t90 = measure.time_to(self.session.since(t0), t0, moving, 0.9, steady)
            self.measured["step_s"][str(side)] = -1.0 if t90 is None else round(t90, 3)
            self.keep_step(side, t0, moving)
            if self.look:
                self.eye(side)
        self.session.halt()

    def keep_step(self, side: int, t0: float, wheels: List[int]) -> None:
        """The step's speed frame by frame, in motor RPM, for the report."""
        cpr = sum(self.cpr[w] for w in wheels) / len(wheels)
        series = measure.speeds(self.session.since(t0 - BEFORE), t0, wheels)
        self.steps[str(side)] = {"command_rpm": self.cruise,
                                 "t": [round(t, 4) for t, _ in series],
                                 "rpm": [round(v * 60.0 / cpr, 2) for _, v in series]}

    def eye(self, side: int) -> None:
        """Two questions while the side turns slowly: where it is, which way it turns."""
        addr = ADDRESSES[side]
        left = self.asker.yes("Address {} is turning now: is it the robot's left side "
                              "(seen from behind)?".format(addr))
        forward = self.asker.yes("Address {}: is that side turning forward (as it would to "
                                 "drive the robot ahead)?".format(addr))
        self.physical[side] = 0 if left else 1
        self.report.found(("left_dir", "right_dir")[side], 1 if forward else -1)

    def top(self, side: int) -> None:
        speeds = self.steady(*both(side, self.max_rpm), limit=MOVE)
        self.session.halt()
        wheels = self.follow[side]
        cpr = sum(self.cpr[w] for w in wheels) / len(wheels)
        top = sum(abs(speeds[w]) for w in wheels) / len(wheels) * 60.0 / cpr
        self.measured["max_rpm"][str(side)] = round(top, 1)
        if top < REACHED * self.cruise:
            self.report.problem("address {} tops out at {:.0f} RPM, below the {} RPM the "
                                "counts per turn were measured at: run again with "
                                "--max-rpm {:.0f}".format(ADDRESSES[side], top,
                                                          self.cruise, top))

    def conclude_top(self) -> None:
        """A side that does not reach ``--max-rpm``: the node's max_rpm is its top."""
        tops = [v for v in self.measured["max_rpm"].values() if v < REACHED * self.max_rpm]
        if tops:
            self.report.found("max_rpm", int(math.floor(min(tops))))

    def moves(self, side: int, rpm: float) -> bool:
        """One probe from rest: does ``rpm`` turn the side's wheels?"""
        t0 = self.session.clock()
        self.session.drive(*both(side, rpm), limit=PROBE + 0.5)
        self.session.wait(PROBE)
        judged = self.session.since(t0 + PROBE - JUDGED)
        self.session.halt()
        wheels = self.follow[side]
        made = measure.travel(judged)
        counts = sum(abs(made[w]) for w in wheels) / len(wheels)
        expected = rpm / 60.0 * JUDGED * sum(self.cpr[w] for w in wheels) / len(wheels)
        return counts >= max(2.0, MOVED * expected)

    def deadband(self, side: int) -> None:
        lo, hi = 0.0, float(self.cruise)
        while hi - lo > DEADBAND_STEP:
            mid = (lo + hi) / 2.0
            if self.moves(side, mid):
                hi = mid
            else:
                lo = mid
        self.measured["deadband_rpm"][str(side)] = round(hi, 1)

    def watchdog(self) -> None:
        """The controller's own stop: a drive, then silence until the wheels are still,
        less what a stop frame takes to stop them."""
        runs = [w for side in (0, 1) for w in self.follow[side]]
        if not runs:
            return
        latency = self.ran_on(silent=False, wheels=runs)
        total = self.ran_on(silent=True, wheels=runs)
        if total is None:
            self.report.problem("the controller kept driving {:.0f} s after the last frame: "
                                "its watchdog is off or longer".format(WATCHDOG_MAX))
            return
        watchdog = total - (latency or 0.0)
        self.report.measured["watchdog_s"] = round(watchdog, 3)
        if watchdog * self.s.rate < 2.5:
            self.report.problem("the controller stops after {:.2f} s without a frame; at "
                                "rate {:g} Hz one late frame stops the robot: raise rate to "
                                "{:.0f} or more".format(watchdog, self.s.rate,
                                                        math.ceil(2.5 / watchdog)))
        self.asker.say("watchdog: {:.3f} s (the manual says {:g} s)".format(
            watchdog, MANUAL_WATCHDOG))

    def ran_on(self, silent: bool, wheels: List[int]) -> Optional[float]:
        """Seconds at full speed the wheels ran on after the last frame (``silent``)
        or a stop frame; None if they did not stop within ``WATCHDOG_MAX``."""
        t0 = self.session.clock()
        self.session.drive(self.cruise, self.cruise, limit=MOVE + WATCHDOG_MAX)
        self.session.wait(SETTLE + WINDOW)
        before = self.session.since(t0 + SETTLE)
        if silent:
            self.session.silence()
        else:
            self.session.stop()
        stop_frame = self.session.last_write       # the stop frame, just written
        still = self.session.wait_still(WATCHDOG_MAX)
        # silent: the last frame before the silence (one may have been on its way)
        event = self.session.last_write if silent else stop_frame
        self.session.halt()
        if not still or event is None:
            return None
        after = [s for s in self.session.since(before[-1].t) if s.t > before[-1].t]
        return measure.run_on(before, after, event, wheels)

    # --- what it means ---------------------------------------------------------------
    def conclude_wiring(self) -> None:
        r = self.report
        for side in (0, 1):
            if self.follow[side] and sorted(self.follow[side]) != EXPECTED[side]:
                r.problem("encoders {} follow address {}; the node reads {} as its wheels: "
                          "swap the encoder cables at the controller".format(
                              " ".join(chassis.WHEELS[w] for w in self.follow[side]),
                              ADDRESSES[side],
                              " ".join(chassis.WHEELS[w] for w in EXPECTED[side])))
        if self.look and all(self.follow):
            if self.physical[0] == self.physical[1]:
                r.problem("both addresses were seen turning the same side: check the "
                          "answers, or the motor cables")
            else:
                r.found("swap_sides", self.physical[0] == 1)
        if self.cpr:
            counts_per_turn(r, self.cpr)


def counts_per_turn(r: Report, cpr: Dict[int, float]) -> None:
    """The four wheels' counts per motor turn: whether they agree, and the gear ratio
    they mean with the configured diameter and encoder scale."""
    mean = sum(cpr.values()) / len(cpr)
    r.measured["counts_per_motor_rev"] = {chassis.WHEELS[w]: round(v, 3)
                                          for w, v in sorted(cpr.items())}
    odd = [w for w, v in cpr.items() if abs(v / mean - 1.0) > WHEELS_AGREE]
    if odd and len(cpr) == 4:
        r.problem("the wheels do not agree: {} per motor turn (mean {:.2f}); the node "
                  "takes one mm_per_count for all four: check that wheel's encoder and "
                  "gearbox".format(", ".join("{} {:.2f}".format(chassis.WHEELS[w],
                                                                cpr[w])
                                             for w in sorted(odd)), mean))
    gear = kinematics.gear_ratio_from(mean, r.settings.wheel_diameter, r.settings.mm_per_count)
    r.found("gear_ratio", round(gear, 3))
