"""What each diagnostic status of the driver says, for /diagnostics on either ROS.

A ``Status`` holds a level, a summary and key/value pairs, as diagnostic_msgs/
DiagnosticStatus does; ``Tasks`` fills one per concern from the link, the drive, the
odometry and the latest feedback frame. The levels are DiagnosticStatus's.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Callable, List, NamedTuple, Optional, Tuple

from ..core import chassis, health, protocol
from ..core.command import SOURCE_NONE, Drive
from ..core.faults import FaultWatch
from ..core.frame_clock import FrameClock
from ..core.link import SerialLink
from ..core.motion import (
    DEFAULT_VOICE,
    DRIVER_FAULT,
    FAULTS,
    INACTIVE,
    MOTORS_DISABLED,
    RC_OVERRIDE,
    MotionState,
    Voice,
    words,
)
from ..core.odometry import Odometry
from ..core.settings import Settings

OK, WARN, ERROR = 0, 1, 2
#: The statuses, in the order they are published.
NAMES = ("serial link", "motor drivers", "BMS and sensors", "battery", "RC override",
         "bumpers", "commands", "motion")
#: A keepalive below this fraction of ~rate is a WARN.
KEEPALIVE_WARN_FRACTION = 0.8
#: Each status's hardware_id, as diagnostic_updater's setHardwareID would set it.
HARDWARE_ID = "F407 motion controller on {}"


class Status:
    """One diagnostic status: level, summary and values (diagnostic_updater's wrapper)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.level = OK
        self.message = ""
        self.values: List[Tuple[str, str]] = []

    def summary(self, level: int, message: str) -> None:
        self.level = level
        self.message = message

    def merge_summary(self, level: int, message: str) -> None:
        """diagnostic_updater's mergeSummary: a message of the same kind (OK or not) is
        appended, a worse one replaces it; the level is the worse of the two."""
        if (level > OK) == (self.level > OK):
            self.message = "; ".join(m for m in (self.message, message) if m)
        elif level > self.level:
            self.message = message
        self.level = max(self.level, level)

    def add(self, key: str, value: object) -> None:
        self.values.append((key, str(value)))


class Rate:
    """Events per second of a growing counter, between two readings."""

    def __init__(self, counter: Callable[[], int]) -> None:
        self._counter = counter
        self._last: Optional[Tuple[float, int]] = None
        self.value = 0.0

    def read(self) -> float:
        now, n = time.monotonic(), self._counter()
        if self._last is not None and now > self._last[0]:
            self.value = (n - self._last[1]) / (now - self._last[0])
        self._last = (now, n)
        return self.value


FrameCheck = Callable[["Tasks", Status, protocol.Feedback], None]


def from_feedback(check: FrameCheck) -> Callable[["Tasks", Status], Status]:
    """A status made from the latest feedback frame: WARN "no feedback yet" without one."""
    def fill(self: "Tasks", stat: Status) -> Status:
        fb = self.feedback()
        if fb is None:
            stat.summary(WARN, "no feedback yet")
        else:
            check(self, stat, fb)
        return stat
    fill.__doc__ = check.__doc__
    return fill


@dataclass
class Tasks:
    """What each diagnostic status says; ``feedback()`` returns the latest frame or
    None, ``missed()`` the messages subscribers missed."""

    s: Settings
    link: SerialLink
    drive: Drive
    odometry: Odometry
    feedback: Callable[[], Optional[protocol.Feedback]]
    missed: Callable[[], int]
    #: The latest motion state (``motion_state``), None before the first.
    motion: Callable[[], Optional[MotionState]] = lambda: None
    #: When the controller sent each frame (the stamps), None where nobody tracks it.
    frame_clock: Optional[FrameClock] = None
    #: The node's faults of its own, None where nobody counts them.
    faults: Optional[FaultWatch] = None
    #: How the node words what differs in it (its private names, how to activate it).
    voice: Voice = DEFAULT_VOICE

    def __post_init__(self) -> None:
        link, drive = self.link, self.drive
        self._fb_rate = Rate(lambda: link.parser.stats.frames)
        self._cmd_rate = Rate(lambda: drive.commands)
        self._tx_rate = Rate(lambda: link.stats.frames_written)

    def by_name(self) -> List[Tuple[str, Callable[[Status], Status]]]:
        """Each status's name and the method that fills it, in ``NAMES`` order."""
        return list(zip(NAMES, (self.link_status, self.drivers, self.comm, self.battery,
                                self.rc, self.bumpers, self.commands, self.motion_status)))

    def all(self) -> List[Status]:
        """Every status, filled now."""
        return [fill(Status(name)) for name, fill in self.by_name()]

    def link_level(self) -> Tuple[int, str]:
        ln = self.link
        heard, now = ln.heard_at(), time.monotonic()
        if heard is None:
            return ERROR, "serial port {} not open".format(ln.port)
        if not health.fresh(heard, now, self.s.feedback_timeout):
            return ERROR, "no valid feedback for {:.1f} s: the controller is silent".format(
                now - heard)
        return OK, "connected, feedback arriving"

    def link_status(self, stat: Status) -> Status:
        ln, ps = self.link, self.link.parser.stats
        level, msg = self.link_level()
        if level == OK and (ps.length_errors or self.odometry.dropped):
            level = WARN
            msg = "connected; frames rejected (see counts)"
        stat.summary(level, msg)
        last = ln.stats.last_frame_time
        for key, value in (
                ("connected", ln.connected), ("port", ln.port), ("baud", ln.baud),
                ("feedback frames/s", "{:.1f}".format(self._fb_rate.read())),
                ("commands/s", "{:.1f}".format(self._cmd_rate.read())),
                ("control frames/s", "{:.1f}".format(self._tx_rate.read())),
                ("keepalive target (Hz)", "{:.1f}".format(self.s.rate)),
                ("time since last valid frame (s)",
                 "never" if last is None else "{:.2f}".format(time.monotonic() - last)),
                ("feedback frames", ps.frames), ("checksum errors", ps.checksum_errors),
                ("resyncs", ps.resyncs), ("bytes skipped", ps.bytes_skipped),
                ("rejected length bytes", ps.length_errors),
                ("rejected length values", ", ".join(
                    "0x{:02X} x{}".format(k, v) for k, v in sorted(ps.length_values.items()))
                 or "none"),
                ("odometry deltas dropped", self.odometry.dropped),
                *self._stamps(),
                ("write failures", ln.stats.write_failures),
                ("messages missed by subscribers not reading", self.missed()),
                ("reconnects", max(ln.stats.connects - 1, 0))):
            stat.add(key, value)
        return stat

    def _stamps(self) -> List[Tuple[str, Any]]:
        """Where the stamps come from, and how late the reader is behind the line."""
        clock = self.frame_clock
        if clock is None:
            return []
        p50, worst = clock.lateness_ms()
        timer = ("a frame every {:.2f} ms".format(clock.period * 1000)
                 if clock.period is not None else "learning")
        source = "the controller's timer" if clock.known else "the read time (learning)"
        return [("stamps", source), ("controller's timer", timer),
                ("reader lateness p50 (ms)", "{:.1f}".format(p50)),
                ("reader lateness max (ms)", "{:.1f}".format(worst)),
                ("frames renumbered (lost)", clock.renumbered),
                ("timer relearnt (rate changed)", clock.restarts)]

    @from_feedback
    def drivers(self, stat: Status, fb: protocol.Feedback) -> None:
        lost = fb.lost_wheels
        if lost:
            stat.summary(ERROR, words(DRIVER_FAULT, wheels=", ".join(lost)))
        else:
            stat.summary(OK, "all four drivers answer")
        for n, down in zip(chassis.WHEELS, fb.driver_lost):
            stat.add(n + " driver", "LOST" if down else "ok")

    @from_feedback
    def comm(self, stat: Status, fb: protocol.Feedback) -> None:
        problems = []
        if fb.bms_lost:
            problems.append("BMS communication lost")
        if fb.sensor_lost:
            problems.append("temperature/humidity sensor lost")
        stat.summary(WARN if problems else OK, "; ".join(problems) or "BMS and sensor answer")
        stat.add("BMS", "LOST" if fb.bms_lost else "ok")
        stat.add("temperature/humidity sensor", "LOST" if fb.sensor_lost else "ok")
        if not fb.sensor_lost:
            stat.add("temperature (degC)", fb.temperature)
            stat.add("humidity (%)", fb.humidity)

    @from_feedback
    def battery(self, stat: Status, fb: protocol.Feedback) -> None:
        if fb.bms_lost:
            stat.summary(WARN, "battery state unknown: BMS communication lost")
            return
        s = self.s
        if fb.soc < s.battery_error_percentage:
            stat.summary(ERROR, "battery critical: {} %".format(fb.soc))
        elif fb.soc < s.battery_warn_percentage:
            stat.summary(WARN, "battery low: {} %".format(fb.soc))
        else:
            stat.summary(OK, "battery {} %".format(fb.soc))
        stat.add("state of charge (%)", fb.soc)
        stat.add("voltage (V)", "{:.1f}".format(fb.voltage))
        stat.add("current (A)", "{:.2f}".format(fb.current))
        stat.add("cycle count", fb.cycles)

    @from_feedback
    def rc(self, stat: Status, fb: protocol.Feedback) -> None:
        if fb.rc_active:
            stat.summary(WARN, words(RC_OVERRIDE))
        else:
            stat.summary(OK, "RC transmitter idle")
        stat.add("RC active", fb.rc_active)

    @from_feedback
    def bumpers(self, stat: Status, fb: protocol.Feedback) -> None:
        hit = [n for n, on in (("front", fb.front_bumper), ("rear", fb.rear_bumper)) if on]
        stat.summary(WARN if hit else OK, ("triggered: " + ", ".join(hit)) if hit else "clear")
        stat.add("front", fb.front_bumper)
        stat.add("rear", fb.rear_bumper)
        stat.add("front sensor enabled", self.s.front_bumper)
        stat.add("rear sensor enabled", self.s.rear_bumper)

    def commands(self, stat: Status) -> Status:
        d, gate, now = self.drive, self.drive.gate, time.monotonic()
        holding = d.timed_out(now)
        if gate.held:
            stat.summary(OK, words(INACTIVE, self.voice))
        elif not gate.enabled:
            stat.summary(WARN, words(MOTORS_DISABLED, self.voice))
        elif holding:
            stat.summary(OK, "command timeout holds the robot at 0 (last source {})"
                         .format(d.source))
        elif d.source == SOURCE_NONE:
            stat.summary(OK, "no command yet")
        else:
            stat.summary(OK, "driven by " + d.source)
        last = d.last_command_time()
        stat.add("source", d.source)
        stat.add("motors enabled", gate.enabled)
        stat.add("held inactive", gate.held)
        stat.add("timeout holding", holding)
        stat.add("command timeout (s)", d.cmd_timeout)
        stat.add("time since last command (s)",
                 "never" if last is None else "{:.2f}".format(now - last))
        stat.add("commands received", d.commands)
        stat.add("idle mode", self.s.idle_mode)
        tx = self._tx_rate.value
        if gate.enabled and self.link.connected and 0 < tx < KEEPALIVE_WARN_FRACTION * self.s.rate:
            stat.merge_summary(WARN, "keepalive {:.1f} Hz below target {:.1f} Hz".format(
                tx, self.s.rate))
        return stat

    def motion_status(self, stat: Status) -> Status:
        """``motion_state`` as a status: ERROR for a fault, WARN for a switch or a state."""
        st = self.motion()
        if st is None:
            stat.summary(WARN, "not assessed yet")
            return stat
        level = OK if st.can_move else ERROR if st.reasons[0] in FAULTS else WARN
        stat.summary(level, st.detail)
        stat.add("can move", st.can_move)
        stat.add("reasons", " ".join(st.reasons) or "none")
        faults = self.faults
        if faults is not None:
            if faults.count and level == OK:
                stat.merge_summary(WARN, "{} internal fault(s) caught, the last: {}".format(
                    faults.count, faults.last))
            stat.add("internal faults", faults.count)
            stat.add("last internal fault", faults.last or "none")
        return stat


class DiagnosticTypes(NamedTuple):
    """diagnostic_msgs of one ROS generation, and how its DiagnosticStatus takes a level
    (a number on ROS 1, one byte on ROS 2)."""

    DiagnosticArray: type
    DiagnosticStatus: type
    KeyValue: type
    level: Callable[[int], Any]


def diagnostic_array(tasks: Tasks, types: DiagnosticTypes, node_name: str, stamp: Any) -> Any:
    """Every status, filled now, as one DiagnosticArray: each named ``node: status`` with
    the controller's port as its hardware id, as diagnostic_updater names them."""
    hardware_id = HARDWARE_ID.format(tasks.s.port)
    msg = types.DiagnosticArray(status=[
        types.DiagnosticStatus(level=types.level(st.level),
                               name="{}: {}".format(node_name, st.name), message=st.message,
                               hardware_id=hardware_id,
                               values=[types.KeyValue(key=k, value=v) for k, v in st.values])
        for st in tasks.all()])
    msg.header.stamp = stamp
    return msg
