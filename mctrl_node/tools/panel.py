"""``mctrl-tool panel``: drive the chassis with keys and watch every feedback field.

The Linux counterpart of the vendor's Windows test tool (the manual's section 4.1): open
a port, drive forward, back and turn, stop, clear and save the real-time data. stdlib
curses only. Control frames go out at 10 Hz whatever the keyboard does (at once when a
key changes the command); with no drive key for 0.5 s the dead-man stops the chassis;
every way out (q, Ctrl-C, SIGTERM, SIGHUP when the terminal closes, an error) ends with a
braked stop frame.
"""
from __future__ import annotations

import curses
import logging
import os
import sys
import threading
import time
from typing import Any, List, Optional

from ..core import chassis
from ..core import protocol as p
from ..core.keepalive import KeepaliveWriter
from ..core.link import SerialLink
from ..core.settings import Settings
from .capture import command_text
from .explain import battery_text
from .feed import own_fault
from .guard import SignalGuard
from .panel_model import DEADMAN, DriveControl, FeedbackView

MIN_WIDTH, MIN_HEIGHT = 80, 24
REDRAW = 0.1
#: curses key codes and characters -> what they do. ``s`` saves the log (as the
#: vendor's tool copies its data), so back is ``x`` beside the arrow: a technician who
#: presses ``s`` out of WASD habit gets a saved file, never a robot driving backwards.
KEYS = {curses.KEY_UP: "up", ord("w"): "up", curses.KEY_DOWN: "down", ord("x"): "down",
        curses.KEY_LEFT: "left", ord("a"): "left", curses.KEY_RIGHT: "right",
        ord("d"): "right", ord(" "): "stop"}
SWITCHES = {ord("l"): "latched", ord("b"): "idle_mode", ord("f"): "front_bumper",
            ord("r"): "rear_bumper"}
HELP = [
    "arrows, or W X A D  drive: forward, back, turn left / right on the spot",
    "space               stop (braked)",
    "+ / -               speed step up / down",
    "l                   latched driving on / off (off: the dead-man stops after {:.1f} s)"
    .format(DEADMAN),
    "b                   at rest: brake or coast",
    "f / r               front / rear bumper sensor enable",
    "c                   clear the data log",
    "s                   save the data log to a timestamped file",
    "?                   this help (any key closes it)",
    "q                   quit (a braked stop is the last frame sent)",
]


def render(port: str, baud: int, link: SerialLink, view: FeedbackView, ctl: DriveControl,
           sent: Optional[bytes], width: int, height: int, message: str) -> List[str]:
    """The screen as lines of text."""
    now = time.monotonic()
    state = "connected" if link.connected else "waiting for the port (retrying every second)"
    out = ["mctrl-tool panel  link: {}  {:.0f} frames/s  {} at {} baud".format(
        state, view.rate(now), port, baud), "-" * (width - 1)]
    fb = view.last
    out.append(" wheel      " + "".join("{:>12}".format(w) for w in chassis.WHEELS))
    if fb is None:
        out += [" no feedback yet"] + [""] * 5
    else:
        out.append(" encoder    " + "".join("{:>12}".format(e) for e in fb.encoders))
        out.append(" speed m/s  " + "".join("{:>12.3f}".format(v) for v in view.speeds))
        out.append(" driver     " + "".join("{:>12}".format("LOST" if d else "ok")
                                            for d in fb.driver_lost))
        out.append(" battery    {}   BMS {}".format(battery_text(fb),
                                                     "LOST" if fb.bms_lost else "ok"))
        out.append(" bumpers    front {}  rear {}   RC {}".format(
            "TRIGGERED" if fb.front_bumper else "clear", "TRIGGERED" if fb.rear_bumper else
            "clear", "HAS CONTROL" if fb.rc_active else "idle"))
        out.append(" climate    {} degC  {} % RH   sensor 1 {}".format(
            fb.temperature, fb.humidity, "LOST" if fb.sensor_lost else "ok"))
    st = link.parser.stats
    out.append(" frames {}  checksum errors {}  length errors {}  bytes skipped {}  "
               "resyncs {}".format(st.frames, st.checksum_errors, st.length_errors,
                                   st.bytes_skipped, st.resyncs))
    out.append(" sent       " + (p.hexdump(sent) if sent else "nothing yet"))
    out.append("            " + (command_text(p.unpack_command(sent)) if sent else ""))
    out.append(" motion     " + view.motion.line(
        ctl.drive, fb, link.connected, view.latest.fresh(ctl.settings, now),
        (ctl.front_bumper, ctl.rear_bumper)))
    out.append(" drive      {}  step {} RPM (+/-)  at rest: {} (b)  bumper sensors "
               "F {} R {} (f/r)".format("LATCHED (l)" if ctl.latched else "dead-man (l)",
                                        ctl.step, ctl.idle_mode,
                                        "on" if ctl.front_bumper else "off",
                                        "on" if ctl.rear_bumper else "off"))
    out += ["-" * (width - 1), " data log ({} lines; c clears, s saves)".format(len(view.log))]
    room = height - len(out) - 1
    out += [" " + line for line in view.lines(room)]
    out += [""] * (height - 1 - len(out))
    out.append(" arrows/WXAD drive  space stop  ? help  q quit   " + message)
    return [line[:width - 1] for line in out[:height]]


class ToMessageLine(logging.Handler):
    """The link's log lines go to the panel's message line and data log: written to the
    terminal behind curses' back they would break the screen."""

    def __init__(self, panel: "Panel") -> None:
        super().__init__(logging.INFO)
        self.panel = panel

    def emit(self, record: logging.LogRecord) -> None:
        text = record.getMessage()
        self.panel.message = text
        self.panel.view.note(text)


class Panel:
    """The curses loop: keys in, screen out; owns the link and the frame writer."""

    def __init__(self, port: str, baud: int, settings: Settings) -> None:
        self.port, self.baud = port, baud
        self.view = FeedbackView(settings)
        self.ctl = DriveControl(settings)
        log = logging.getLogger("mctrl.panel.link")
        log.propagate = False
        log.setLevel(logging.INFO)
        log.handlers = [ToMessageLine(self)]
        self.link = SerialLink(port, baud, on_frame=self._on_frame, logger=log)
        self.sent: Optional[bytes] = None
        self.writer = KeepaliveWriter(self.ctl.drive, self._write,
                                      lambda: self.link.connected_since,
                                      rate=chassis.KEEPALIVE_RATE)
        self.quit = threading.Event()
        self.message = ""
        self.help = False

    def _on_frame(self, fb: p.Feedback, t: float) -> None:
        self.view(fb, t)
        stall = self.view.motion.on_frame(self.ctl.drive, fb, t)
        if stall is not None:
            self.writer.poke()
            self.view.note("stalled: " + stall)

    def _write(self, frame: bytes) -> bool:
        ok = self.link.write(frame)
        if ok:
            self.sent = frame
        return ok

    def run(self) -> int:
        with SignalGuard(event=self.quit):
            return self._run()

    def _run(self) -> int:
        # ncurses believes exported LINES/COLUMNS over the terminal's real size; a stale
        # pair (some shells and test runners export them) would cut the screen.
        for name in ("LINES", "COLUMNS"):
            os.environ.pop(name, None)
        self.link.start()
        self.writer.start()
        try:
            curses.wrapper(self._loop)
        finally:
            sent = self.link.close(final=p.stop_frame(self.ctl.front_bumper,
                                                       self.ctl.rear_bumper))
            self.writer.stop()
        fault = self.fault()
        if fault:
            print("mctrl-tool panel: {} ({})".format(
                fault, "stop frame sent" if sent else "STOP FRAME NOT SENT"), file=sys.stderr)
            return 1
        print("mctrl-tool panel: {}".format("stop frame sent, port closed" if sent else
                                            "port closed (no stop frame: not connected)"))
        return 0

    def fault(self) -> str:
        """What ended the reader or the writer for a fault of the panel's own ("")."""
        return own_fault(self.link, self.writer.fault)

    def _loop(self, screen: Any) -> None:
        curses.curs_set(0)
        screen.timeout(int(REDRAW * 1000))
        while not self.quit.is_set() and not self.fault():
            key = screen.getch()
            if key != -1:
                self._key(key)
            self._draw(screen)

    def _key(self, key: int) -> None:
        now = time.monotonic()
        if self.help:
            self.help = False
        elif key in KEYS:
            if self.ctl.command(KEYS[key], now):
                self.writer.poke()
        elif key in SWITCHES:
            self.writer.drive = self.ctl.toggle(SWITCHES[key])
            self.writer.poke()
        elif key in (ord("+"), ord("="), ord("-")):
            self.ctl.faster(key != ord("-"))
        elif key == ord("c"):
            self.view.clear()
            self.message = "data log cleared"
        elif key == ord("s"):
            self._save()
        elif key == ord("?"):
            self.help = True
        elif key == ord("q"):
            self.quit.set()

    def _save(self) -> None:
        try:
            path, count = self.view.save()
        except OSError as err:
            self.message = "cannot save the log: {}".format(err.strerror or err)
        else:
            self.message = "saved {} lines to {}".format(count, path)

    def _draw(self, screen: Any) -> None:
        height, width = screen.getmaxyx()
        screen.erase()
        if width < MIN_WIDTH or height < MIN_HEIGHT:
            screen.addstr(0, 0, "terminal too small: the panel needs {}x{}, this is {}x{}"
                          .format(MIN_WIDTH, MIN_HEIGHT, width, height)[:width - 1])
        else:
            lines = HELP if self.help else render(
                self.port, self.baud, self.link, self.view, self.ctl, self.sent, width,
                height, self.message)
            for row, line in enumerate(lines[:height]):
                screen.addstr(row, 0, line[:width - 1])
        screen.refresh()


def run_panel(port: str, baud: int, settings: Settings) -> int:
    return Panel(port, baud, settings).run()
