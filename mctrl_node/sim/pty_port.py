"""The emulated controller's end of the serial cable: a pseudo-terminal.

No ROS. The emulator owns the pty master; the node opens the slave (``path``) as it
would a USB-serial adapter. With ``link_path`` a stable symlink points at the slave and
survives unplug/replug, as a udev symlink does.
"""
from __future__ import annotations

import errno
import os
import select
import threading
import tty
from typing import Optional

#: Errors of a pty whose other side is closed, or that was unplugged in between.
GONE = (errno.EIO, errno.EBADF)
READ_CHUNK = 4096


class PtyPort:
    """A pty pair whose master side this process reads and writes."""

    def __init__(self, link_path: Optional[str] = None) -> None:
        self.link_path = link_path
        self.slave_name: Optional[str] = None
        self._lock = threading.Lock()
        self._master: Optional[int] = None
        self._slave: Optional[int] = None

    @property
    def path(self) -> str:
        """The device path to give the node."""
        if self.link_path:
            return self.link_path
        if self.slave_name is None:
            raise RuntimeError("emulated port not open")
        return self.slave_name

    @property
    def fd(self) -> Optional[int]:
        """The master's descriptor, or None while unplugged."""
        return self._master

    def open(self) -> str:
        """Create the pty (and the symlink); return the path for the node."""
        master, slave = os.openpty()
        tty.setraw(slave)   # no echo or line editing before the node configures the port
        os.set_blocking(master, False)
        # The slave stays open here too: the tty then survives the node closing it (like
        # a real UART) instead of failing every read on the master with EIO.
        with self._lock:
            self._master, self._slave = master, slave
            self.slave_name = os.ttyname(slave)
        if self.link_path:
            tmp = self.link_path + ".tmp"
            if os.path.lexists(tmp):
                os.unlink(tmp)
            os.symlink(self.slave_name, tmp)
            os.replace(tmp, self.link_path)
        return self.path

    def close(self) -> None:
        """Pull the cable: the tty and the symlink vanish; the node's reads fail."""
        if self.link_path and os.path.islink(self.link_path):
            os.unlink(self.link_path)
        with self._lock:
            fds = (self._master, self._slave)
            self._master = self._slave = None
        for fd in fds:
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass

    def read(self) -> bytes:
        """What the node wrote, without blocking; b"" when nothing (or unplugged)."""
        master = self._master
        if master is None:
            return b""
        try:
            return os.read(master, READ_CHUNK)
        except BlockingIOError:
            return b""
        except OSError as err:
            if err.errno in GONE:
                return b""
            raise

    def write(self, data: bytes) -> int:
        """Write what the tty takes now; returns how many bytes it did not take."""
        with self._lock:
            master = self._master
            if master is None:
                return len(data)
            try:
                written = os.write(master, data)
            except BlockingIOError:
                written = 0
            except OSError as err:
                if err.errno not in GONE:
                    raise
                written = 0
        return len(data) - written

    def wait_writable(self, timeout: float) -> None:
        """Wait up to ``timeout`` for room in the tty's buffer."""
        master = self._master
        if master is None:
            return
        try:
            select.select([], [master], [], timeout)
        except (OSError, ValueError):
            pass
