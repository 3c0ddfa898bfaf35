"""/diagnostics through diagnostic_updater: the link, the drivers, the battery, commands.

Published every ``~diagnostic_period`` (1 s), and at once when the serial link's level
changes: the thread sleeps until the next period or the moment the feedback would go
stale, whichever is first, and is woken when the port opens or closes and by the first
frame after an ERROR. A controller gone silent shows ERROR at ``~feedback_timeout``.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional, Tuple

import diagnostic_updater
import rospy
from diagnostic_msgs.msg import DiagnosticStatus

from ..core import chassis, protocol
from ..core.command import SOURCE_NONE, Drive
from ..core.link import SerialLink
from ..core.odometry import Odometry
from ..core.settings import Settings

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
#: Past the stale moment, so the check that wakes for it finds the feedback stale, s.
STALE_MARGIN = 0.005
#: The shortest ~diagnostic_period honoured, s.
MIN_PERIOD = 0.1


class _Updater(diagnostic_updater.Updater):
    """diagnostic_updater.Updater that reads ~diagnostic_period once, at start.

    The stock one asks the master 4 times a second (an XML-RPC call each time when the
    parameter is not set) and stops publishing when the master is away.
    """

    def __init__(self, period: float) -> None:
        super().__init__()
        self.period = period

    def _check_diagnostic_period(self) -> None:
        pass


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


class Diagnostics:
    """Publishes the tasks on /diagnostics from a thread of its own: every period, and
    at once when the link's level changes."""

    def __init__(self, s: Settings, link: SerialLink, drive: Drive,
                 odometry: Odometry,
                 feedback: Callable[[], Optional[protocol.Feedback]],
                 missed: Callable[[], int] = lambda: 0) -> None:
        self.s = s
        self.link = link
        self.tasks = Tasks(s, link, drive, odometry, feedback, missed)
        self.period = max(MIN_PERIOD, float(rospy.get_param("~diagnostic_period", 1.0)))
        self.updater = _Updater(self.period)
        self.updater.setHardwareID("F407 motion controller on {}".format(s.port))
        t = self.tasks
        for name, fn in (("serial link", t.link_status), ("motor drivers", t.drivers),
                         ("BMS and sensors", t.comm), ("battery", t.battery),
                         ("RC override", t.rc), ("bumpers", t.bumpers),
                         ("commands", t.commands)):
            self.updater.add(name, fn)
        self.level: Optional[int] = None
        self._stopping = False
        self._wake = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="mctrl-diagnostics",
                                        daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stopping = True
        self._wake.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def poke(self) -> None:
        """The link's level may have changed (port opened or closed, feedback back)."""
        self._wake.set()

    def on_frame(self) -> None:
        """Per feedback frame, from the reader: wake the thread if this ends an ERROR."""
        if self.level != OK:
            self._wake.set()

    def _run(self) -> None:
        next_update = time.monotonic()
        while not self._stopping:
            self._wake.clear()       # before looking: a poke from now on is not lost
            now = time.monotonic()
            level = self.tasks.link_level()[0]
            if level != self.level or now >= next_update:
                self.level = level
                next_update = now + self.period
                self._publish()
            self._wake.wait(max(0.0, min(next_update, self._stale_at()) - time.monotonic()))

    def _publish(self) -> None:
        try:
            self.updater.force_update()
        except (OSError, rospy.ROSException) as err:   # the master is gone: keep going
            rospy.logdebug_throttle(10.0, "diagnostics not published: %s", err)

    def _stale_at(self) -> float:
        """When the link turns ERROR for silence if no frame comes (inf: it is not OK)."""
        heard = self.tasks.heard_at()
        if self.level != OK or heard is None:
            return float("inf")
        return heard + self.s.feedback_timeout + STALE_MARGIN


class Tasks:
    """What each diagnostic status says; ``feedback()`` returns the latest frame or
    None, ``missed()`` the messages subscribers missed."""

    def __init__(self, s: Settings, link: SerialLink, drive: Drive, odometry: Odometry,
                 feedback: Callable[[], Optional[protocol.Feedback]],
                 missed: Callable[[], int]) -> None:
        self.s = s
        self.link = link
        self.drive = drive
        self.odometry = odometry
        self.feedback = feedback
        self.missed = missed
        self._fb_rate = Rate(lambda: link.parser.stats.frames)
        self._cmd_rate = Rate(lambda: drive.commands)
        self._tx_rate = Rate(lambda: link.stats.frames_written)

    def heard_at(self) -> Optional[float]:
        """Since when silence counts: the last valid frame, else the port's opening."""
        last = self.link.stats.last_frame_time
        return self.link.connected_since if last is None else last

    def link_level(self) -> Tuple[int, str]:
        ln = self.link
        heard = self.heard_at() if ln.connected else None
        if heard is None:
            return ERROR, "serial port {} not open".format(ln.port)
        since = time.monotonic() - heard
        if since > self.s.feedback_timeout:
            return ERROR, "no valid feedback for {:.1f} s: the controller is silent".format(since)
        return OK, "connected, feedback arriving"

    def link_status(self, stat: diagnostic_updater.DiagnosticStatusWrapper):
        ln, ps = self.link, self.link.parser.stats
        level, msg = self.link_level()
        if level == OK and (ps.length_errors or self.odometry.dropped):
            level = WARN
            msg = "connected; frames rejected (see counts)"
        stat.summary(level, msg)
        last = ln.stats.last_frame_time
        stat.add("connected", str(ln.connected))
        stat.add("port", ln.port)
        stat.add("baud", str(ln.baud))
        stat.add("feedback frames/s", "{:.1f}".format(self._fb_rate.read()))
        stat.add("commands/s", "{:.1f}".format(self._cmd_rate.read()))
        stat.add("control frames/s", "{:.1f}".format(self._tx_rate.read()))
        stat.add("keepalive target (Hz)", "{:.1f}".format(self.s.rate))
        stat.add("time since last valid frame (s)",
                 "never" if last is None else "{:.2f}".format(time.monotonic() - last))
        stat.add("feedback frames", str(ps.frames))
        stat.add("checksum errors", str(ps.checksum_errors))
        stat.add("resyncs", str(ps.resyncs))
        stat.add("bytes skipped", str(ps.bytes_skipped))
        stat.add("rejected length bytes", str(ps.length_errors))
        stat.add("rejected length values", ", ".join(
            "0x{:02X} x{}".format(k, v) for k, v in sorted(ps.length_values.items())) or "none")
        stat.add("odometry deltas dropped", str(self.odometry.dropped))
        stat.add("write failures", str(ln.stats.write_failures))
        stat.add("messages missed by subscribers not reading", str(self.missed()))
        stat.add("reconnects", str(max(ln.stats.connects - 1, 0)))
        return stat

    def _need_feedback(self, stat) -> Optional[protocol.Feedback]:
        fb = self.feedback()
        if fb is None:
            stat.summary(WARN, "no feedback yet")
        return fb

    def drivers(self, stat):
        fb = self._need_feedback(stat)
        if fb is None:
            return stat
        lost = [n for n, down in zip(chassis.WHEELS, fb.driver_lost) if down]
        if lost:
            stat.summary(ERROR, "communication lost: " + ", ".join(lost))
        else:
            stat.summary(OK, "all four drivers answer")
        for n, down in zip(chassis.WHEELS, fb.driver_lost):
            stat.add(n + " driver", "LOST" if down else "ok")
        return stat

    def comm(self, stat):
        fb = self._need_feedback(stat)
        if fb is None:
            return stat
        problems = []
        if fb.bms_lost:
            problems.append("BMS communication lost")
        if fb.sensor_lost:
            problems.append("temperature/humidity sensor lost")
        stat.summary(WARN if problems else OK, "; ".join(problems) or "BMS and sensor answer")
        stat.add("BMS", "LOST" if fb.bms_lost else "ok")
        stat.add("temperature/humidity sensor", "LOST" if fb.sensor_lost else "ok")
        if not fb.sensor_lost:
            stat.add("temperature (degC)", str(fb.temperature))
            stat.add("humidity (%)", str(fb.humidity))
        return stat

    def battery(self, stat):
        fb = self._need_feedback(stat)
        if fb is None:
            return stat
        if fb.bms_lost:
            stat.summary(WARN, "battery state unknown: BMS communication lost")
            return stat
        s = self.s
        if fb.soc < s.battery_error_percentage:
            stat.summary(ERROR, "battery critical: {} %".format(fb.soc))
        elif fb.soc < s.battery_warn_percentage:
            stat.summary(WARN, "battery low: {} %".format(fb.soc))
        else:
            stat.summary(OK, "battery {} %".format(fb.soc))
        stat.add("state of charge (%)", str(fb.soc))
        stat.add("voltage (V)", "{:.1f}".format(fb.voltage))
        stat.add("current (A)", "{:.2f}".format(fb.current))
        stat.add("cycle count", str(fb.cycles))
        return stat

    def rc(self, stat):
        fb = self._need_feedback(stat)
        if fb is None:
            return stat
        if fb.rc_active:
            stat.summary(WARN, "the RC transmitter has control: ROS commands are overridden")
        else:
            stat.summary(OK, "RC transmitter idle")
        stat.add("RC active", str(fb.rc_active))
        return stat

    def bumpers(self, stat):
        fb = self._need_feedback(stat)
        if fb is None:
            return stat
        hit = [n for n, on in (("front", fb.front_bumper), ("rear", fb.rear_bumper)) if on]
        stat.summary(WARN if hit else OK, ("triggered: " + ", ".join(hit)) if hit else "clear")
        stat.add("front", str(fb.front_bumper))
        stat.add("rear", str(fb.rear_bumper))
        stat.add("front sensor enabled", str(self.s.front_bumper))
        stat.add("rear sensor enabled", str(self.s.rear_bumper))
        return stat

    def commands(self, stat):
        d, now = self.drive, time.monotonic()
        holding = d.timed_out(now)
        if not d.enabled:
            stat.summary(WARN, "motors disabled (coasting): commands ignored")
        elif holding:
            stat.summary(OK, "command timeout holds the robot at 0 (last source {})"
                         .format(d.source))
        elif d.source == SOURCE_NONE:
            stat.summary(OK, "no command yet")
        else:
            stat.summary(OK, "driven by " + d.source)
        last = d.last_command_time()
        stat.add("source", d.source)
        stat.add("motors enabled", str(d.enabled))
        stat.add("timeout holding", str(holding))
        stat.add("command timeout (s)", str(d.cmd_timeout))
        stat.add("time since last command (s)",
                 "never" if last is None else "{:.2f}".format(now - last))
        stat.add("commands received", str(d.commands))
        stat.add("idle mode", self.s.idle_mode)
        tx = self._tx_rate.value
        if d.enabled and self.link.connected and tx < 0.8 * self.s.rate and tx > 0:
            stat.mergeSummary(WARN, "keepalive {:.1f} Hz below target {:.1f} Hz".format(
                tx, self.s.rate))
        return stat
