"""The serial link to the controller: owns the port, reads feedback, reconnects.

No ROS here. One reader thread opens the port (exclusively), feeds a FeedbackParser and
hands each frame to a callback; when the port is missing, busy or not permitted it says
why once and retries every ``retry_interval`` seconds, and when the port vanishes while
running (USB unplugged) it closes it and does the same. ``write()`` is safe from any
thread; ``close(final)`` writes a last frame, flushes it, and latches the link shut so
nothing is written after it.

A fault of the program's own in the reader (a frame's callback, the capture's tap) goes
to ``on_fault``: the node's ``faults.FaultWatch`` counts it and the reader goes on. A
link without one (the field tools') takes the first such fault as the end: the stop
frame, the link shut, ``fault`` says what happened; the tool sees it and exits.
"""
from __future__ import annotations

import errno
import logging
import os
import select
import termios
import threading
import time
from typing import Callable, Optional

import serial

from . import protocol
from .capture import FROM_CONTROLLER, TO_CONTROLLER
from .faults import one_line

LOG = logging.getLogger(__name__)

READ_TIMEOUT = 0.05
WRITE_TIMEOUT = 0.2
RETRY_INTERVAL = 1.0
#: Upper bound of one read; a full line-rate second at 115200 baud is ~11.5 kB.
READ_CHUNK = 4096

FrameCallback = Callable[[protocol.Feedback, float], None]
StateCallback = Callable[[bool], None]
FaultCallback = Callable[[BaseException], None]
#: Sees every chunk read (``<``) and every frame written (``>``): a capture.
Tap = Callable[[str, bytes], None]


class LinkError(Exception):
    """The port cannot be used; the message says what to do about it.

    ``busy`` is True when another program holds the port (it is opened exclusively).
    """

    def __init__(self, message: str, busy: bool = False) -> None:
        super().__init__(message)
        self.busy = busy


def is_busy_error(err: Exception) -> bool:
    code = getattr(err, "errno", None)
    return code in (errno.EAGAIN, errno.EWOULDBLOCK, errno.EBUSY) or "exclusively lock" in str(err)


def open_port(port: str, baud: int = protocol.BAUD_DEFAULT, read_timeout: float = READ_TIMEOUT,
              write_timeout: float = WRITE_TIMEOUT) -> serial.Serial:
    """Open ``port`` exclusively, 8N1; LinkError with the reason and the fix if it fails."""
    try:
        return serial.Serial(port, baud, timeout=read_timeout, write_timeout=write_timeout,
                             exclusive=True)
    except (OSError, serial.SerialException, ValueError) as err:
        raise LinkError(explain_open_error(port, err), busy=is_busy_error(err)) from err


def explain_open_error(port: str, err: Exception) -> str:
    """A one-line reason and fix for a failed open of ``port``."""
    code = getattr(err, "errno", None)
    text = str(err)
    if code == errno.ENOENT or "No such file" in text:
        return ("serial port {} does not exist: check the cable and the port name "
                "(ls /dev/ttyUSB* /dev/ttyACM* /dev/serial/by-id/)".format(port))
    if code == errno.EACCES or "Permission denied" in text:
        return ("permission denied on {}: add yourself to the dialout group "
                "(sudo usermod -aG dialout $USER, then log in again)".format(port))
    if is_busy_error(err):
        return ("serial port {} is in use by another program (another MCtrlNode, a serial "
                "terminal, ModemManager?): find it with 'fuser -v {}'".format(port, port))
    return "cannot open serial port {}: {}".format(port, text)


def read_burst(ser: serial.Serial, timeout: float) -> bytes:
    """Whatever has arrived on ``ser``, waiting at most ``timeout``: one select and one
    read per burst. pyserial's ``read(in_waiting or 1)`` takes two reads for every frame
    (the first byte, then the rest) and most of the reader's CPU. b"" on a timeout or a
    ``cancel_read()``."""
    fd = getattr(ser, "fd", None)
    abort = getattr(ser, "pipe_abort_read_r", None)
    if fd is None or abort is None:        # not pyserial's POSIX port: the portable way
        return ser.read(min(max(ser.in_waiting, 1), READ_CHUNK))
    ready, _, _ = select.select([fd, abort], [], [], timeout)
    if abort in ready:                     # cancel_read()
        os.read(abort, 1000)
        return b""
    if not ready:
        return b""
    data = os.read(fd, READ_CHUNK)
    if not data:   # readable but empty: the device is gone (USB unplugged)
        raise serial.SerialException("device reports readiness to read but returned no "
                                     "data (device disconnected?)")
    return data


def write_frame(ser: serial.Serial, frame: bytes) -> None:
    """Write ``frame``: one ``os.write`` when the line takes it whole (pyserial's write
    adds a select and a timer to every call), pyserial's write, with its timeout, for
    whatever the line did not take."""
    fd = getattr(ser, "fd", None)
    if fd is None:                         # not pyserial's POSIX port: the portable way
        ser.write(frame)
        return
    try:
        n = os.write(fd, frame)            # pyserial opens the port non-blocking
    except BlockingIOError:
        n = 0
    if n < len(frame):
        ser.write(frame[n:])


def try_open(link: "SerialLink") -> Optional[str]:
    """Open the link's port; None on success, else the one-line reason."""
    try:
        link.open_once()
    except LinkError as err:
        return str(err)
    return None


class LinkStats:
    """Counters of the link; read them from any thread (plain ints)."""

    __slots__ = ("frames_written", "write_failures", "connects", "disconnects",
                 "last_frame_time")

    def __init__(self) -> None:
        self.frames_written = 0
        self.write_failures = 0
        self.connects = 0
        self.disconnects = 0
        #: time.monotonic() of the last valid feedback frame, or None.
        self.last_frame_time: Optional[float] = None


class LinkPort:
    """The open port to the controller, shared by the reader and every writer: frames
    written under one lock, the last one on ``shut``, and the port closed; its reader is
    ``SerialLink``'s."""

    def __init__(self, port: str, baud: int, tap: Optional[Tap], logger: logging.Logger,
                 on_connection: Optional[StateCallback]) -> None:
        self.port = port
        self.baud = baud
        self.stats = LinkStats()
        self._tap = tap
        self._log = logger
        self._on_connection = on_connection
        self._serial: Optional[serial.Serial] = None
        self._lock = threading.Lock()      # guards _serial for writers and _closed
        self._closed = False
        self._final_sent = False
        #: time.monotonic() of the current connection's start, or None while not connected.
        self.connected_since: Optional[float] = None

    def _shut(self, final: Optional[bytes]) -> bool:
        """Latch the port shut, writing ``final`` first; whether the first call's final
        frame reached the port."""
        with self._lock:
            if not self._closed:
                self._closed = True
                if final is not None:
                    self._final_sent = self._write_locked(final, flush=True)
            return self._final_sent

    @property
    def connected(self) -> bool:
        return self.connected_since is not None

    def heard_at(self) -> Optional[float]:
        """Since when silence counts: the last valid frame, else the opening (None: closed)."""
        since, last = self.connected_since, self.stats.last_frame_time
        return None if since is None else since if last is None else last

    @property
    def closed(self) -> bool:
        return self._closed

    # --- writing -------------------------------------------------------------------------
    def write(self, frame: bytes) -> bool:
        """Send one frame; False if the port is not open, closed for good, or failed."""
        with self._lock:
            if self._closed:
                return False
            return self._write_locked(frame, flush=False)

    def _write_locked(self, frame: bytes, flush: bool) -> bool:
        ser = self._serial
        if ser is None or self.connected_since is None:
            self.stats.write_failures += 1
            return False
        try:
            write_frame(ser, frame)
            if flush:
                ser.flush()
        except serial.SerialTimeoutException:
            self.stats.write_failures += 1
            self._log.warning("write to %s timed out: the line is saturated or stuck", self.port)
            return False
        except (OSError, serial.SerialException, termios.error) as err:
            # termios.error (not an OSError): the drain of a port that went away
            self.stats.write_failures += 1
            self._log.warning("write to %s failed (%s): reconnecting", self.port, err)
            self._broken()
            return False
        self.stats.frames_written += 1
        if self._tap is not None:
            self._tap(TO_CONTROLLER, frame)
        return True

    def _broken(self) -> None:
        """Tell the reader the port is gone; the reader owns closing and reopening."""
        self.connected_since = None
        self._cancel_read()

    def _cancel_read(self) -> None:
        """Wake the reader from a blocking read."""
        ser = self._serial
        if ser is not None:
            try:
                ser.cancel_read()
            except (OSError, serial.SerialException):
                pass

    def _close_port(self) -> None:
        with self._lock:
            ser, self._serial = self._serial, None
            was_connected = self.connected_since is not None
            self.connected_since = None
        if ser is not None:
            try:
                ser.close()
            except (OSError, serial.SerialException):
                pass
        if was_connected and self._on_connection is not None:
            self._on_connection(False)


class SerialLink(LinkPort):
    """The port to the controller and the thread that reads it."""

    def __init__(self, port: str, baud: int = protocol.BAUD_DEFAULT, *,
                 on_frame: FrameCallback, on_connection: Optional[StateCallback] = None,
                 parser: Optional[protocol.FeedbackParser] = None,
                 retry_interval: float = RETRY_INTERVAL, read_timeout: float = READ_TIMEOUT,
                 write_timeout: float = WRITE_TIMEOUT, tap: Optional[Tap] = None,
                 logger: logging.Logger = LOG, on_fault: Optional[FaultCallback] = None) -> None:
        super().__init__(port, baud, tap, logger, on_connection)
        self.parser = parser if parser is not None else protocol.FeedbackParser()
        self._on_frame = on_frame
        self._on_fault = on_fault
        #: The fault that ended a link without ``on_fault``: its one line, "" while none.
        self.fault = ""
        self._retry = retry_interval
        self._read_timeout = read_timeout
        self._write_timeout = write_timeout
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._last_error: Optional[str] = None
        self._fresh = False   # a new connection the reader has not announced yet

    # --- lifecycle -----------------------------------------------------------------------
    def start(self) -> None:
        """Start the reader thread; it opens the port and keeps it open."""
        if self._thread is not None:
            raise RuntimeError("link already started")
        self._thread = threading.Thread(target=self._run, name="mctrl-link-reader", daemon=True)
        self._thread.start()

    def open_once(self) -> None:
        """Open the port now or raise LinkError (for tools that should fail fast)."""
        self.adopt(open_port(self.port, self.baud, self._read_timeout, self._write_timeout))

    def adopt(self, ser: serial.Serial) -> None:
        """Use an already open port (before start()); the reader announces it."""
        self.parser.reset()
        with self._lock:
            self._serial = ser
            self.connected_since = time.monotonic()
        self.stats.connects += 1
        self._fresh = True

    def close(self, final: Optional[bytes] = None, timeout: float = 2.0) -> bool:
        """Write ``final`` (a stop frame) and flush it, then shut the link for good.

        After this returns no thread can write again. Returns True if ``final`` reached
        the port (False: no port open, or the write failed); called again, what the
        first call's final frame did.
        """
        sent = self._shut(final)
        self._stop.set()
        self._cancel_read()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)
        else:
            self._close_port()
        return sent

    # --- reading -------------------------------------------------------------------------
    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                try:
                    self._step()
                except Exception as err:   # the reader's guard: see _faulted
                    self._faulted(err)
                    self._stop.wait(self._read_timeout)   # no hot loop on a fault
        finally:
            self._close_port()

    def _faulted(self, err: BaseException) -> None:
        """A fault of the program's own in the reader: ``on_fault``'s, or, without it,
        the end of the link: the stop frame, and the link shut."""
        if self._on_fault is not None:
            self._on_fault(err)
            return
        self.fault = one_line(err)
        self._log.error("internal fault in the serial reader: %s: sending the stop frame "
                        "and closing %s", self.fault, self.port, exc_info=err)
        self.close(final=protocol.stop_frame())

    def _step(self) -> None:
        """One pass of the reader: open the port if it is not, announce it, read."""
        if self._serial is None:
            err = try_open(self)
            if err is not None:
                if err != self._last_error:
                    self._log.error("%s; retrying every %.0f s", err, self._retry)
                    self._last_error = err
                self._stop.wait(self._retry)
                return
        if self._fresh:
            self._fresh = False
            if self._last_error is not None or self.stats.connects > 1:
                self._log.info("serial port %s open again", self.port)
            else:
                self._log.info("serial port %s open at %d baud", self.port, self.baud)
            self._last_error = None
            if self._on_connection is not None:
                self._on_connection(True)
        self._read_some()

    def _read_some(self) -> None:
        ser = self._serial
        assert ser is not None
        try:
            data = read_burst(ser, self._read_timeout)
        except (OSError, serial.SerialException, TypeError) as err:
            # TypeError: pyserial's read after a concurrent close; treat as a lost port.
            if self._stop.is_set():
                return
            self.stats.disconnects += 1
            self._log.error("serial port %s lost (%s): retrying every %.0f s",
                            self.port, err, self._retry)
            self._last_error = "lost"
            self._close_port()
            self._stop.wait(self._retry)
            return
        if self.connected_since is None and not self._stop.is_set():
            # A writer found the port broken; reopen it.
            self.stats.disconnects += 1
            self._close_port()
            return
        if not data:
            return
        now = time.monotonic()
        if self._tap is not None:
            self._tap(FROM_CONTROLLER, data)
        frames = self.parser.feed(data)
        if frames:
            self.stats.last_frame_time = now
            for fb in frames:
                try:
                    self._on_frame(fb, now)
                except Exception as err:   # that frame dropped, the next ones handed on
                    self._faulted(err)
                    if self._stop.is_set():
                        return
