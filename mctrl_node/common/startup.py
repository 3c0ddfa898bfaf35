"""The start-up order both nodes follow, and its exits.

1. the command line, checked before anything of ROS (a typo fails at once, exit 2);
2. the port claimed exclusively before the node joins the graph (a second driver on a
   held port exits 1 and never disturbs the first);
3. the node joins ROS and reads its parameters (bad ones: exit 2 with the reason);
4. the capture file (exit 1 when it cannot be written), the node, its start, the wait
   for the end, and the shutdown that writes the stop frame last.

Each generation's ``main`` calls these in that order with what is its ROS's.
"""
from __future__ import annotations

import sys
from typing import Callable, Optional

import serial

from ..core.capture import CaptureWriter
from ..core.link import LinkError, open_port
from ..core.settings import NODE_NAME, Settings, UsageError, make_settings, positional
from .driver import open_capture
from .node import DriverNode

#: The GIL changes hands every 5 ms by default: the keepalive writer waiting that long
#: behind another thread stretched its gaps beside two CPU hogs
#: (docs/performance.md, "Measured choices").
SWITCH_INTERVAL = 0.001
#: Step 2's exit, status 1: another driver holds the port.
BUSY = "{}; not starting a second driver on it."


class Refused(Exception):
    """A start (or a managed node's configure) that cannot go on: the sentence for the
    user and the exit status it means."""

    def __init__(self, text: str, status: int) -> None:
        super().__init__(text)
        self.text = text
        self.status = status


def line_buffered() -> None:
    """Log lines reach a pipe or a file (a launcher, systemd, a test) as they are written."""
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(line_buffering=True)


def fail(text: str, status: int) -> int:
    """One line for the user on stderr; the exit status."""
    print("{}: {}".format(NODE_NAME, text), file=sys.stderr)
    return status


def command_line(user: list) -> dict:
    """The vendor's positional arguments (``user``: argv[0] and the user's words), checked
    as settings; UsageError says what is wrong."""
    given = positional(user)
    make_settings({}, given)
    return given


def claim(port: str, baud: int) -> Optional[serial.Serial]:
    """Open the port before the node exists. LinkError when another driver holds it
    (the caller exits 1); None when it is missing or not permitted (the link says why
    and retries)."""
    try:
        return open_port(port, baud)
    except LinkError as err:
        if err.busy:
            raise
        return None


def claim_or_refuse(port: str, baud: int) -> Optional[serial.Serial]:
    """``claim``, with another driver on the port as Refused (status 1)."""
    try:
        return claim(port, baud)
    except LinkError as err:
        raise Refused(BUSY.format(err), 1) from err


def capture_for(settings: Settings, opened: Optional[serial.Serial],
                say: Callable[[str], None]) -> Optional[CaptureWriter]:
    """The capture file, or Refused (status 1, the port released) when it cannot be
    written."""
    try:
        return open_capture(settings, say)
    except OSError as err:
        if opened is not None:
            opened.close()
        raise Refused("cannot write the capture file {}: {} (check the capture "
                      "parameter)".format(settings.capture, err.strerror or err), 1) from err


def serve(settings: Settings, opened: Optional[serial.Serial],
          make: Callable[[Settings, Optional[serial.Serial], Optional[CaptureWriter]],
                         DriverNode],
          wait: Callable[[DriverNode], None], say: Callable[[str], None],
          fatal: Callable[[str], None]) -> int:
    """Step 4: open the capture, make and start the node, ``wait`` until it should end,
    then shut it down (the stop frame last, whatever ended it)."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    try:
        capture = capture_for(settings, opened, say)
    except Refused as err:
        fatal(err.text)
        return fail(err.text, err.status)
    node = make(settings, opened, capture)
    try:
        node.start()
        wait(node)
    finally:
        node.shutdown("exit")
    return 0


def bad_settings(err: UsageError, usage: str, opened: Optional[serial.Serial],
                 log: Callable[[str], None]) -> int:
    """Step 3's exit: the reason in the node's log and on stderr, the port released."""
    log(str(err))
    if opened is not None:
        opened.close()
    return fail("{}. {}".format(err, usage), 2)
