"""The serial session of ``commission`` and ``calibrate``: the port, the feedback it
records, the one frame the tool sends (repeated, capped in time), the questions to the
person at the robot, and the stop frame on every way out.

No ROS here. One writer thread, owned by ``Session``: it repeats the current frame every
``PERIOD`` (the manual's keepalive) until the move's time is up, then sends stop frames;
``silence()`` sends nothing (the watchdog test). Every way out (the end, an error, a
signal, EOF on stdin, a lost link) goes through ``close()``, which writes the stop frame
last. A fault of the tool's own in the reader or the writer ends the run at once: the
stop frame, then ``Faulted`` (exit status 1) at the procedure's next wait; no tool
drives on blind.
"""
from __future__ import annotations

import bisect
import collections
import threading
import time
import traceback
from typing import Callable, Deque, List, Optional, TextIO

from ..core import chassis, health
from ..core import protocol as p
from ..core.faults import one_line
from ..core.link import LinkError, SerialLink
from ..core.settings import Settings
from . import measure
from .feed import own_fault
from .measure import Sample

PERIOD = 1.0 / chassis.KEEPALIVE_RATE
#: Every length byte: the session records what the controller sends, right or wrong.
ANY_LENGTH = range(256)


class Aborted(Exception):
    """The run was stopped before its end (a signal, EOF, a lost link): exit status 3."""


class PortRefused(Exception):
    """The port cannot be used (missing, busy, not permitted): exit status 2."""


class Faulted(Exception):
    """A fault of the tool's own in its reader or writer ended the run, after the stop
    frame: exit status 1."""


class Session:
    """The port and the tool's one command; use as a context manager."""

    def __init__(self, port: str, baud: int, clock: Callable[[], float] = time.monotonic,
                 feedback_timeout: float = Settings().feedback_timeout) -> None:
        self.clock = clock
        #: No feedback for this long: the controller stopped answering (the node's rule).
        self.feedback_timeout = feedback_timeout
        self.samples: Deque[Sample] = collections.deque(maxlen=200000)
        self.link = SerialLink(port, baud, on_frame=self._on_frame,
                               parser=p.FeedbackParser(ANY_LENGTH))
        try:
            self.link.open_once()
        except LinkError as err:
            raise PortRefused(str(err)) from err
        self._lock = threading.Lock()
        self._frame: Optional[bytes] = p.stop_frame()
        self._until = float("inf")
        self.last_write: Optional[float] = None
        self.stop_sent = False
        #: A fault that ended the writer: its one line, "" while none.
        self.fault = ""
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._thread = threading.Thread(target=self._run, name="mctrl-session", daemon=True)

    def __enter__(self) -> "Session":
        self.link.start()
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --- what is sent --------------------------------------------------------------------
    def send(self, frame: bytes, limit: float) -> None:
        """Send ``frame`` now and every ``PERIOD`` for at most ``limit`` s, then stop."""
        with self._lock:
            self._frame, self._until = frame, self.clock() + limit
        self._write(frame)
        self._wake.set()

    def drive(self, a100: int, a101: int, limit: float) -> None:
        """Motor RPM of address 100 and 101 (raw, as a /CtrlCmd), capped at ``limit`` s."""
        self.send(p.encode_command(a100, a101), limit)

    def stop(self) -> None:
        """Braked stop frames from now on."""
        self.send(p.stop_frame(), float("inf"))

    def silence(self) -> None:
        """Nothing written from now on (the controller's watchdog is on its own)."""
        with self._lock:
            self._frame = None

    def close(self) -> None:
        """The stop frame, flushed, last; then the writer and the reader end."""
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(2.0)
        self.stop_sent = self.link.close(final=p.stop_frame())

    def _write(self, frame: bytes) -> None:
        if self.link.write(frame):
            self.last_write = self.clock()

    def _run(self) -> None:
        try:
            self._repeat()
        except Exception as err:   # the writer's guard: the stop frame, then the end
            self.fault = one_line(err)
            traceback.print_exc()
            self.stop_sent = self.link.close(final=p.stop_frame())

    def _repeat(self) -> None:
        while not self._stop.is_set():
            self._wake.wait(PERIOD)
            self._wake.clear()
            self._tick()

    def _tick(self) -> None:
        """The current frame again, or a stop frame once its time is up."""
        with self._lock:
            if self._frame is not None and self.clock() >= self._until:
                self._frame, self._until = p.stop_frame(), float("inf")
            frame = self._frame
        if frame is not None and not self._stop.is_set():
            self._write(frame)

    # --- what comes back -----------------------------------------------------------------
    def _on_frame(self, fb: p.Feedback, t: float) -> None:
        self.samples.append(Sample(t, fb.encoders, fb.length_byte))

    def since(self, t: float) -> List[Sample]:
        """The samples that arrived at ``t`` or later (the list is in time order)."""
        samples = list(self.samples)
        return samples[bisect.bisect_left(samples, (t,)):]

    def wait_still(self, timeout: float) -> bool:
        """Wait until no count changed for ``measure.STILL`` s; False after ``timeout``."""
        return self.wait(timeout, lambda: measure.still_since(
            self.since(self.clock() - measure.STILL), self.clock()))

    def halt(self, timeout: float = 2.0) -> bool:
        """Stop frames from now on, and wait until every wheel is still."""
        self.stop()
        return self.wait_still(timeout)

    def check(self) -> None:
        """Faulted after a fault in the reader or the writer; Aborted when the link is
        gone or the feedback stopped."""
        fault = own_fault(self.link, self.fault)
        if fault:
            self.stop_sent = self.link.close(final=p.stop_frame())
            raise Faulted(fault)
        if not self.link.connected:
            raise Aborted("the serial link was lost")
        last = self.link.stats.last_frame_time
        if last is not None and not health.fresh(last, self.clock(), self.feedback_timeout):
            raise Aborted("no feedback for {:g} s (feedback_timeout): the controller stopped "
                          "answering".format(self.feedback_timeout))

    def wait(self, seconds: float, until: Optional[Callable[[], bool]] = None) -> bool:
        """Wait ``seconds`` (or until ``until()``), checking the link; True if ``until``
        held."""
        end = self.clock() + seconds
        while self.clock() < end:
            self.check()
            if until is not None and until():
                return True
            self._stop.wait(min(0.02, max(0.0, end - self.clock())))
        return False


class Asker:
    """Questions to the person at the robot: one line on ``out`` ending in ``]: `` with
    the unit in the brackets; the answer is one line of ``inp`` (a script can answer)."""

    def __init__(self, inp: TextIO, out: TextIO) -> None:
        self.inp = inp
        self.out = out

    def ask(self, question: str, unit: str) -> str:
        self.out.write("{} [{}]: ".format(question, unit))
        self.out.flush()
        line = self.inp.readline()
        if not line:
            raise Aborted("end of input: no answer to {!r}".format(question))
        if not self.inp.isatty():
            self.out.write("\n")        # a script's answer is not echoed: end the line
        return line.strip()

    def yes(self, question: str) -> bool:
        while True:
            answer = self.ask(question, "yes/no").lower()
            if answer in ("y", "yes"):
                return True
            if answer in ("n", "no"):
                return False
            self.say("please answer yes or no")

    def number(self, question: str, unit: str) -> float:
        while True:
            answer = self.ask(question, unit)
            try:
                return float(answer.replace(",", "."))
            except ValueError:
                self.say("please answer a number in {}".format(unit))

    def say(self, text: str) -> None:
        print(text, file=self.out, flush=True)
