"""The start-up order both nodes follow, and its exits.

1. the command line, checked before anything of ROS (a typo fails at once, exit 2);
2. the port claimed exclusively before the node joins the graph (a second driver on a
   held port exits 1 and never disturbs the first);
3. the node joins ROS and reads its parameters (bad ones: exit 2 with the reason);
4. the capture file (exit 1 when it cannot be written), the node, its start, the wait
   for the end, and the shutdown that writes the stop frame last.

Each generation's ``main`` calls these in that order with what is its ROS's. The
sentences the start says (unusual settings, a model that disagrees, the first line) are
here too.
"""
from __future__ import annotations

import gc
import platform
import sys
from typing import Callable, List, Optional, Protocol, Tuple

import serial

from ..core import chassis, protocol
from ..core.capture import CaptureWriter
from ..core.link import LinkError, open_port
from ..core.settings import NODE_NAME, Settings, UsageError, make_settings, positional
from .driver import open_capture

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


def command_line(user: list) -> Tuple[dict, Settings]:
    """The vendor's positional arguments (``user``: argv[0] and the user's words), and
    the settings they make alone (checked: UsageError says what is wrong)."""
    given = positional(user)
    return given, make_settings({}, given)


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


class Node(Protocol):
    """What the start-up needs of a generation's node."""

    @property
    def settings(self) -> Settings: ...

    def info(self, text: str) -> None: ...

    def warn(self, text: str) -> None: ...

    @property
    def fault(self) -> str: ...

    def start(self) -> None: ...

    def shutdown(self, reason: str = "") -> None: ...


def serve(settings: Settings, opened: Optional[serial.Serial],
          make: Callable[[Settings, Optional[serial.Serial], Optional[CaptureWriter]], Node],
          wait: Callable[[Node], None], say: Callable[[str], None],
          fatal: Callable[[str], None]) -> int:
    """Step 4: open the capture, make and start the node, ``wait`` until it should end,
    then shut it down (the stop frame last, whatever ended it); 1 after a lasting
    internal fault, so that respawn starts it again."""
    sys.setswitchinterval(SWITCH_INTERVAL)
    try:
        capture = capture_for(settings, opened, say)
    except Refused as err:
        fatal(err.text)
        return fail(err.text, err.status)
    node = make(settings, opened, capture)
    try:
        begin(node)
        wait(node)
    finally:
        node.shutdown("exit")
    return exit_status(node)


#: The exit status of a node a lasting internal fault ended.
FAULT_STATUS = 1


def freeze() -> None:
    """Keep the objects of start-up out of every later collection: a full one walks the
    ROS client's and the messages' objects holding the GIL, long enough to stretch a
    keepalive gap, and costs CPU on every pass (docs/performance.md, "Measured choices")."""
    gc.freeze()


def exit_status(node: Node) -> int:
    """0, or ``FAULT_STATUS`` with the fault on stderr when a lasting one ended it."""
    if node.fault:
        return fail("exiting for an internal fault: {} (stop frame sent; respawn starts "
                    "the node again)".format(node.fault), FAULT_STATUS)
    return 0


def begin(node: Node) -> None:
    """Start the node, with the warnings its settings deserve before and the line that
    says what it drives after."""
    for text in settings_warnings(node.settings):
        node.warn(text)
    node.start()
    node.info(started_line(node.settings, platform.python_version()))


def bad_settings(err: UsageError, usage: str, opened: Optional[serial.Serial],
                 log: Callable[[str], None]) -> int:
    """Step 3's exit: the reason in the node's log and on stderr, the port released."""
    log(str(err))
    if opened is not None:
        opened.close()
    return fail("{}. {}".format(err, usage), 2)


#: The parameters a file written for an earlier node sets the odometry's covariance with.
COVARIANCE_DIAGONALS = ("pose_covariance_diagonal", "twist_covariance_diagonal")
DEFAULTS = Settings()


def settings_warnings(s: Settings) -> List[str]:
    """Settings that are legal but rarely what a user wants."""
    out = []
    if s.cmd_timeout <= 0:
        out.append("~cmd_timeout is 0: the command timeout is OFF; the robot keeps the last "
                   "command until told otherwise (the controller's own 500 ms watchdog still "
                   "needs our keepalive to stay quiet)")
    if s.rate < 1.0 / chassis.CONTROLLER_WATCHDOG:
        out.append("~rate {:.2f} Hz is below {:.0f} Hz: the controller stops the chassis "
                   "after {:.0f} ms without a frame".format(
                       s.rate, 1.0 / chassis.CONTROLLER_WATCHDOG,
                       chassis.CONTROLLER_WATCHDOG * 1000))
    if s.max_rpm > protocol.RPM_MAX:
        out.append("~max_rpm {} is above the protocol limit; using {}".format(
            s.max_rpm, protocol.RPM_MAX))
    given = [name for name in COVARIANCE_DIAGONALS if getattr(s, name) != getattr(DEFAULTS, name)]
    if given:
        out.append("~{}: odom takes only the z, roll and pitch entries now; its x, y and yaw "
                   "covariance is propagated from ~odom_travel_variance and "
                   "~odom_turn_variance (mctrl-tool calibrate --noise measures them; "
                   "diff_drive_controller's file still takes the diagonals whole)".format(
                       " and ~".join(given)))
    return out


def description_warning(text: str, s: Settings) -> Optional[str]:
    """A robot_description whose wheels differ from what the odometry uses (or that is
    no URDF): one line that says so and what to do; None when it agrees."""
    # ROS 1's check only: the XML reader would cost the ROS 2 node memory
    from ..core import description

    try:
        lines = description.disagreements(text, s)
    except description.ModelError as err:
        return "robot_description {}: RViz cannot show the chassis".format(err)
    if not lines:
        return None
    return ("robot_description disagrees with this node's parameters: {}. RViz and "
            "odometry will not match: make the model with `mctrl-tool urdf` from the "
            "node's parameter file (docs/description.md)".format("; ".join(lines)))


def started_line(s: Settings, python: str) -> str:
    """The node's first info line: what it drives and how."""
    return ("MCtrlNode: {} at {} baud, directions left {:+d} right {:+d}, keepalive {:.1f} Hz, "
            "command timeout {:.2f} s; Python {}".format(s.port, s.baud, s.left_dir,
                                                         s.right_dir, s.rate, s.cmd_timeout,
                                                         python))

