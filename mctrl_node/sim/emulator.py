"""An emulated F407 motion controller on a pseudo-terminal.

No ROS: the node under test sees only a tty. ``Emulator`` runs one thread that reads
control frames from the pty, hands them to the ``Firmware`` model and sends feedback
frames at a fixed rate through the ``Faults`` switches. Give the node ``emulator.path``
(a stable symlink when ``link_path`` is set, which survives unplug/replug).
"""
from __future__ import annotations

import collections
import math
import select
import threading
import time
from typing import Callable, Deque, List, NamedTuple, Optional, Tuple

from ..core import protocol
from .faults import SPLIT_PAUSE, Faults
from .firmware import Firmware
from .pty_port import PtyPort
from .replay import Replay
from .truth import MANUAL, Truth

#: Physics step while waiting for bytes, s.
TICK = 0.005
#: Woken up to this late (s), the thread still makes every frame the controller's
#: timer made meanwhile, each with its own time, and sends them late: to the node, a
#: slow line, as a real controller's timer does not miss. Later (unplugged, the test
#: process stopped) the timer's missed frames are skipped, its phase kept.
CATCH_UP = 1.0


class Received(NamedTuple):
    """A control frame as the emulator received it."""

    time: float          # time.monotonic()
    command: protocol.Command


class Made(NamedTuple):
    """A feedback frame as the controller made it: when (its counts were read then,
    ``time.monotonic()``) and what it said."""

    time: float
    feedback: protocol.Feedback


class Adapter:
    """The USB serial adapter between the controller and the host: each frame's bytes
    take their time on the wire at ``baud`` (0: none), then wait for the latency timer
    (a free-running ``latency`` s period; 0: none) to be handed over together."""

    def __init__(self, latency: float, baud: int) -> None:
        self.latency = latency
        self.baud = baud
        self.held: Deque[Tuple[float, bytes]] = collections.deque()

    @property
    def direct(self) -> bool:
        return not (self.latency or self.baud)

    def take(self, now: float, data: bytes) -> None:
        wire = protocol.frame_time(len(data), self.baud) if self.baud else 0.0
        self.held.append((now + wire, data))

    def due(self) -> float:
        """When the next bytes are handed over (inf: none held)."""
        if not self.held:
            return float("inf")
        ready = self.held[0][0]
        if not self.latency:
            return ready
        return math.ceil(ready / self.latency) * self.latency

    def release(self, now: float) -> List[bytes]:
        """What is handed over at ``now``."""
        out: List[bytes] = []
        while self.held and self.due() <= now:
            out.append(self.held.popleft()[1])
        return out


class Emulator:
    """The controller side of the serial protocol, on a pty.

    ``firmware`` holds the chassis state (set what it reports with
    ``firmware.set_reported``), ``faults`` the fault switches, ``port`` the pty. With
    ``replay`` the feedback comes from a capture instead of the firmware model. The
    chassis is ``truth`` (what the robot really is; by default the manual's figures),
    its feedback rate among it.
    """

    def __init__(self, *, truth: Truth = MANUAL, link_path: Optional[str] = None,
                 history: int = 100000, clock: Callable[[], float] = time.monotonic,
                 replay: Optional[Replay] = None,
                 encoders: Tuple[int, int, int, int] = (0, 0, 0, 0)) -> None:
        self.feedback_rate = truth.feedback_rate
        self.replay = replay
        self.firmware = Firmware(truth, encoders)
        self.faults = Faults()
        self.port = PtyPort(link_path)
        self._clock = clock
        self._cond = threading.Condition()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.parser = protocol.CommandParser()
        self.received: Deque[Received] = collections.deque(maxlen=history)
        self.raw_rx = bytearray()           # every byte received, for wire-level checks
        self.adapter = Adapter(truth.adapter_latency, truth.line_baud)
        #: Every feedback frame the controller made, in order (the truth of a stamp).
        self.made: Deque[Made] = collections.deque(maxlen=history)
        self.period = (1.0 / truth.feedback_rate) * (1.0 + truth.clock_ppm * 1e-6)
        self.frames_sent = 0
        self.bytes_dropped = 0              # feedback the pty could not take (nobody reading)

    # --- lifecycle ---------------------------------------------------------------------
    @property
    def path(self) -> str:
        """The device path to give the node."""
        return self.port.path

    @property
    def slave_name(self) -> Optional[str]:
        return self.port.slave_name

    def start(self) -> "Emulator":
        if self.port.fd is None:
            self.port.open()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="mctrl-emulator", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None
        self.port.close()

    def __enter__(self) -> "Emulator":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def unplug(self) -> None:
        """Pull the cable: the tty (and the symlink) vanish; the node's reads fail."""
        self.port.close()

    def replug(self) -> str:
        """Plug the cable back: a new tty behind the same symlink."""
        return self.port.open()

    # --- what tests look at ------------------------------------------------------------
    def inject(self, data: bytes, timeout: float = 2.0) -> None:
        """Write raw bytes to the node now (garbage, hand-made frames). Unlike the
        periodic feedback, this waits while the tty's buffer is full (up to ``timeout``)."""
        end = time.monotonic() + timeout
        view = memoryview(data)
        while view:
            left = self.port.write(bytes(view))
            if not left:
                return
            view = view[len(view) - left:]
            if time.monotonic() > end or self.port.fd is None:
                self.bytes_dropped += left
                return
            self.port.wait_writable(0.01)

    def wait_for(self, predicate: Callable[[], bool], timeout: float = 5.0) -> bool:
        """Wait until ``predicate()`` holds (checked on every received frame)."""
        end = time.monotonic() + timeout
        with self._cond:
            while not predicate():
                left = end - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(min(left, 0.05))
        return True

    def received_since(self, t: float) -> List[Received]:
        """The frames received at or after ``t``, with the time each was read."""
        with self._cond:
            return [r for r in self.received if r.time >= t]

    def commands_since(self, t: float) -> List[protocol.Command]:
        return [r.command for r in self.received_since(t)]

    def commands_from(self, t: float,
                      first: Callable[[protocol.Command], bool]) -> List[protocol.Command]:
        """In wire order, the commands from the first one received at or after ``t`` that
        ``first`` accepts (none if none does). Frames read in one go share a time, so
        ``commands_since`` that frame's time would also hold the frames before it."""
        since = self.commands_since(t)
        start = next((i for i, c in enumerate(since) if first(c)), len(since))
        return since[start:]

    def made_since(self, t: float) -> List[Made]:
        """The feedback frames made at or after ``t``, in order."""
        with self._cond:
            return [m for m in self.made if m.time >= t]

    def last_command(self) -> Optional[protocol.Command]:
        with self._cond:
            return self.received[-1].command if self.received else None

    # --- the loop ----------------------------------------------------------------------
    def _run(self) -> None:
        next_fb = self._clock()
        while not self._stop.is_set():
            fd = self.port.fd
            if fd is None:
                self._stop.wait(TICK)
                self.firmware.advance(self._clock())
                continue
            wait = max(0.0, min(next_fb - self._clock(), TICK,
                                self.adapter.due() - self._clock()))
            try:
                ready, _, _ = select.select([fd], [], [], wait)
            except (OSError, ValueError):
                continue  # fd closed by unplug() in between
            if ready:
                data = self.port.read()
                if data:
                    self._receive(data)
                else:   # readable but nothing to read: the pty is going away
                    self._stop.wait(TICK)
            now = self._clock()
            if now >= next_fb:
                # The controller's own timer: the frame is made when it is due (its
                # counts as they were then), however late this thread woke.
                made = next_fb if self.replay is None else now
                self.firmware.advance(made)
                next_fb = self._emit(now, next_fb, made)
            self.firmware.advance(now)
            for data in self.adapter.release(self._clock()):
                self.bytes_dropped += self.port.write(data)

    def _emit(self, now: float, due: float, made: float) -> float:
        """Send what is due at ``now`` (the feedback made at ``made``); return when the
        next feedback is due."""
        if self.replay is not None:
            for chunk in self.replay.take(now):
                self.bytes_dropped += self.port.write(chunk)
            upcoming = self.replay.next_due()
            return now + TICK if upcoming is None else upcoming
        if not self.faults.silent:
            self._send_feedback(made)
        period = self.period
        if now - due <= CATCH_UP:
            return due + period
        return due + period * math.ceil((now - due) / period)

    def _receive(self, data: bytes) -> None:
        now = self._clock()
        commands = self.parser.feed(data)
        with self._cond:
            self.raw_rx += data
            for c in commands:
                self.received.append(Received(now, c))
            if commands:
                self.firmware.receive(commands[-1], now)
            self._cond.notify_all()

    def _send_feedback(self, now: float) -> None:
        fb = self.firmware.feedback()
        with self._cond:
            self.made.append(Made(now, fb))
        pieces = self.faults.shape(protocol.encode_feedback(fb))
        if not self.adapter.direct:
            self.adapter.take(now, b"".join(pieces))
        else:
            for i, piece in enumerate(pieces):
                if i:
                    time.sleep(SPLIT_PAUSE)
                self.bytes_dropped += self.port.write(piece)
        self.frames_sent += 1
