"""An emulated F407 motion controller on a pseudo-terminal.

It behaves as the firmware does (PROTOCOL.md): it decodes control frames, ramps each
side's motors toward the commanded RPM, integrates the four encoders in mm of wheel
travel with the manual's wheel and gearbox, stops by itself when no valid control frame
came for 500 ms, and sends 52-byte feedback frames at a fixed rate. Tests set the
battery, bumpers, comm-lost bits, RC takeover and climate, and inject faults: garbage,
bad checksums or length bytes, split frames, silence, and unplugging the "cable".

No ROS here: the node under test sees only a tty. The emulator owns the pty master;
give the node ``emulator.path`` (a stable symlink when ``link_path`` is set, which
survives unplug/replug the way a udev symlink does).
"""
from __future__ import annotations

import collections
import errno
import math
import os
import select
import threading
import time
import tty
from typing import Callable, Deque, List, NamedTuple, Optional, Tuple

from . import protocol

WATCHDOG = 0.5
FEEDBACK_RATE = 20.0
#: Motor acceleration toward a commanded speed, and braked deceleration (RPM/s).
ACCEL_RPM_S = 6000.0
#: Deceleration when coasting (motor state Free), RPM/s.
COAST_RPM_S = 1500.0
WHEEL_DIAMETER = 0.26
GEAR_RATIO = 16.0
WHEEL_SEPARATION = 0.5
MM_PER_COUNT = 1.0
_TICK = 0.005  # physics step while waiting for bytes, s


class Received(NamedTuple):
    """A control frame as the emulator received it."""

    time: float          # time.monotonic()
    command: protocol.Command


class Pose(NamedTuple):
    """The emulated chassis' true planar pose (m, m, rad), for odometry tests."""

    x: float
    y: float
    theta: float


class Emulator:
    """The controller side of the serial protocol, on a pty."""

    def __init__(self, *, feedback_rate: float = FEEDBACK_RATE,
                 wheel_diameter: float = WHEEL_DIAMETER, gear_ratio: float = GEAR_RATIO,
                 wheel_separation: float = WHEEL_SEPARATION, mm_per_count: float = MM_PER_COUNT,
                 accel: float = ACCEL_RPM_S, coast: float = COAST_RPM_S,
                 watchdog: float = WATCHDOG, encoders: Tuple[int, int, int, int] = (0, 0, 0, 0),
                 link_path: Optional[str] = None,
                 length_byte: int = protocol.FEEDBACK_LENGTH_DEFAULT,
                 history: int = 100000, clock: Callable[[], float] = time.monotonic) -> None:
        self.feedback_rate = feedback_rate
        self.wheel_diameter = wheel_diameter
        self.gear_ratio = gear_ratio
        self.wheel_separation = wheel_separation
        self.mm_per_count = mm_per_count
        self.accel = accel
        self.coast = coast
        self.watchdog = watchdog
        self.link_path = link_path
        self._clock = clock
        self._cond = threading.Condition()
        self._wlock = threading.Lock()
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._master: Optional[int] = None
        self._slave: Optional[int] = None
        self.slave_name: Optional[str] = None
        self.parser = protocol.CommandParser()
        self.received: Deque[Received] = collections.deque(maxlen=history)
        self.raw_rx = bytearray()           # every byte received, for wire-level checks
        self.frames_sent = 0
        self.bytes_dropped = 0              # feedback the pty could not take (nobody reading)
        # firmware state
        self.command: Optional[protocol.Command] = None
        self.last_command_time: Optional[float] = None
        self.watchdog_trips = 0
        self.rpm = [0.0, 0.0]               # actual motor RPM, left and right
        self._mm = [float(e) * mm_per_count for e in encoders]  # LF, RF, LB, RB travel
        self.pose = Pose(0.0, 0.0, 0.0)
        # reported state, settable by tests
        self.soc = 87
        self.voltage_raw = 392
        self.current_raw = -150
        self.cycles = 12
        self.obstacle = 0
        self.comm1 = 0
        self.comm2 = 0
        self.temperature = 24
        self.humidity = 45
        self.length_byte = length_byte
        # faults
        self.silent = False
        self._corrupt: List[str] = []
        self._split = 0
        self._last_step: Optional[float] = None

    # --- lifecycle ---------------------------------------------------------------------
    @property
    def path(self) -> str:
        """The device path to give the node."""
        if self.link_path:
            return self.link_path
        if self.slave_name is None:
            raise RuntimeError("emulator not open")
        return self.slave_name

    def open(self) -> str:
        """Create the pty (and the symlink); return the path for the node."""
        master, slave = os.openpty()
        tty.setraw(slave)   # no echo or line editing before the node configures the port
        os.set_blocking(master, False)
        # The emulator keeps the slave open too: the tty then survives the node closing
        # it (like a real UART) instead of failing every read on the master with EIO.
        with self._wlock:
            self._master, self._slave = master, slave
            self.slave_name = os.ttyname(slave)
        if self.link_path:
            tmp = self.link_path + ".tmp"
            if os.path.lexists(tmp):
                os.unlink(tmp)
            os.symlink(self.slave_name, tmp)
            os.replace(tmp, self.link_path)
        return self.path

    def start(self) -> "Emulator":
        if self._master is None:
            self.open()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="mctrl-emulator", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None
        self._close_fds()
        if self.link_path and os.path.islink(self.link_path):
            os.unlink(self.link_path)

    def __enter__(self) -> "Emulator":
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def unplug(self) -> None:
        """Pull the cable: the tty (and the symlink) vanish; the node's reads fail."""
        if self.link_path and os.path.islink(self.link_path):
            os.unlink(self.link_path)
        self._close_fds()

    def replug(self) -> str:
        """Plug the cable back: a new tty behind the same symlink."""
        return self.open()

    def _close_fds(self) -> None:
        with self._wlock:
            fds = (self._master, self._slave)
            self._master = self._slave = None
        for fd in fds:
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass

    # --- test interface ----------------------------------------------------------------
    def set(self, **fields: int) -> None:
        """Set reported fields: soc, voltage_raw, current_raw, cycles, obstacle, comm1,
        comm2, temperature, humidity, length_byte."""
        for name, value in fields.items():
            if not hasattr(self, name) or name.startswith("_"):
                raise AttributeError("no emulator field {!r}".format(name))
            setattr(self, name, value)

    def set_rc(self, active: bool) -> None:
        self.comm1 = (self.comm1 | protocol.COMM1_RC) if active else (self.comm1 & ~protocol.COMM1_RC)

    def inject(self, data: bytes, timeout: float = 2.0) -> None:
        """Write raw bytes to the node now (garbage, hand-made frames). Unlike the
        periodic feedback, this waits while the tty's buffer is full (up to ``timeout``)."""
        end = time.monotonic() + timeout
        view = memoryview(data)
        while view:
            left = self._write(bytes(view), count_drops=False)
            if not left:
                return
            view = view[len(view) - left:]
            if time.monotonic() > end:
                self.bytes_dropped += left
                return
            master = self._master
            if master is None:
                self.bytes_dropped += left
                return
            try:
                select.select([], [master], [], 0.01)
            except (OSError, ValueError):
                pass

    def corrupt_next(self, count: int = 1, kind: str = "checksum") -> None:
        """Spoil the next ``count`` feedback frames: ``checksum`` or ``length``."""
        if kind not in ("checksum", "length"):
            raise ValueError("kind must be 'checksum' or 'length'")
        with self._cond:
            self._corrupt.extend([kind] * count)

    def split_next(self, count: int = 1) -> None:
        """Send the next ``count`` feedback frames in three writes with pauses between."""
        self._split += count

    @property
    def encoders(self) -> Tuple[int, int, int, int]:
        """The counts the next feedback frame will report (mod 2^32)."""
        m = self.mm_per_count
        return tuple(int(round(v / m)) % protocol.ENCODER_MODULUS  # type: ignore[return-value]
                     for v in self._mm)

    def feedback(self) -> protocol.Feedback:
        """The feedback frame for the current state."""
        return protocol.make_feedback(
            self.encoders, soc=self.soc, voltage_raw=self.voltage_raw,
            current_raw=self.current_raw, cycles=self.cycles, obstacle=self.obstacle,
            comm1=self.comm1, comm2=self.comm2, temperature=self.temperature,
            humidity=self.humidity, length_byte=self.length_byte)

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

    def commands_since(self, t: float) -> List[protocol.Command]:
        with self._cond:
            return [r.command for r in self.received if r.time >= t]

    def last_command(self) -> Optional[protocol.Command]:
        with self._cond:
            return self.received[-1].command if self.received else None

    # --- the firmware ------------------------------------------------------------------
    def _run(self) -> None:
        period = 1.0 / self.feedback_rate
        next_fb = self._clock()
        while not self._stop.is_set():
            master = self._master
            if master is None:
                self._stop.wait(_TICK)
                self._physics(self._clock())
                continue
            now = self._clock()
            wait = max(0.0, min(next_fb - now, _TICK))
            try:
                ready, _, _ = select.select([master], [], [], wait)
            except (OSError, ValueError):
                continue  # fd closed by unplug() in between
            if ready:
                self._read(master)
            now = self._clock()
            self._physics(now)
            if now >= next_fb:
                next_fb += period
                if next_fb <= now:
                    next_fb = now + period
                if not self.silent:
                    self._send_feedback()

    def _read(self, master: int) -> None:
        try:
            data = os.read(master, 4096)
        except BlockingIOError:
            return
        except OSError as err:
            if err.errno in (errno.EIO, errno.EBADF):
                self._stop.wait(_TICK)
                return
            raise
        now = self._clock()
        commands = self.parser.feed(data)
        with self._cond:
            self.raw_rx += data
            for c in commands:
                self.received.append(Received(now, c))
            if commands:
                self._physics(now)
                self.command = commands[-1]
                self.last_command_time = now
            self._cond.notify_all()

    def _physics(self, now: float) -> None:
        """Advance motors, encoders and the true pose to ``now``."""
        last = self._last_step
        self._last_step = now
        if last is None or now <= last:
            return
        dt = now - last
        cmd = self.command
        if cmd is not None and self.last_command_time is not None \
                and now - self.last_command_time > self.watchdog:
            self.command = cmd = None
            self.watchdog_trips += 1
        targets = [0.0, 0.0]
        rates = [self.accel, self.accel]
        if cmd is not None:
            for side, (state, rpm) in enumerate(((cmd.left_state, cmd.left_rpm),
                                                  (cmd.right_state, cmd.right_rpm))):
                if state == protocol.MOTOR_RUN:
                    targets[side] = float(rpm)
                elif state == protocol.MOTOR_FREE:
                    rates[side] = self.coast
        mm_per_rev = math.pi * self.wheel_diameter * 1000.0
        speeds = []
        for side in (0, 1):
            old = self.rpm[side]
            step = rates[side] * dt
            new = min(old + step, targets[side]) if targets[side] > old \
                else max(old - step, targets[side])
            self.rpm[side] = new
            speeds.append((old + new) / 2.0 / self.gear_ratio / 60.0 * mm_per_rev)  # mm/s
        dl, dr = speeds[0] * dt, speeds[1] * dt
        self._mm[0] += dl
        self._mm[2] += dl
        self._mm[1] += dr
        self._mm[3] += dr
        # skid-steer (differential) kinematics, midpoint rule
        ds = (dl + dr) / 2000.0
        dth = (dr - dl) / 1000.0 / self.wheel_separation
        x, y, th = self.pose
        mid = th + dth / 2.0
        self.pose = Pose(x + ds * math.cos(mid), y + ds * math.sin(mid), th + dth)

    def _send_feedback(self) -> None:
        frame = bytearray(protocol.encode_feedback(self.feedback()))
        with self._cond:
            kind = self._corrupt.pop(0) if self._corrupt else None
        if kind == "checksum":
            frame[-1] ^= 0xFF
        elif kind == "length":
            frame[2] = 0x30
            frame[-1] = protocol.checksum(frame[:-1])
        if self._split > 0:
            self._split -= 1
            for a, b in ((0, 5), (5, 30), (30, len(frame))):
                self._write(bytes(frame[a:b]))
                time.sleep(0.003)
        else:
            self._write(bytes(frame))
        self.frames_sent += 1

    def _write(self, data: bytes, count_drops: bool = True) -> int:
        """Write what the tty takes now; returns how many bytes it did not take."""
        with self._wlock:
            master = self._master
            if master is None:
                written = 0
            else:
                try:
                    written = os.write(master, data)
                except BlockingIOError:
                    written = 0
                except OSError as err:
                    if err.errno not in (errno.EIO, errno.EBADF):
                        raise
                    written = 0
            if count_drops:
                self.bytes_dropped += len(data) - written
            return len(data) - written
