"""Faults injected into a node the test starts as its own program (rosrun, ros2 run):
``test/inject/sitecustomize.py`` on its PYTHONPATH patches one method of each thread's
work, which fails while a trigger file exists (``once``: the first call only)."""
from __future__ import annotations

import os
from typing import Dict

from helpers import ROOT, holds_for, wait_until

INJECTOR = os.path.join(ROOT, "test", "inject")
#: Where each thread's work is broken: the method it runs, and the names its faults
#: are logged under (a frame build also fails in the command's own thread).
THREADS: Dict[str, str] = {
    "reader": "mctrl_node.core.odometry:Odometry.update",
    "writer": "mctrl_node.core.command:Drive.frame",
    "diagnostics": "mctrl_node.common.status:Tasks.link_level",
    "CtrlCmd": "mctrl_node.common.intake:Intake.ctrlcmd",
}


class Injection:
    """One thread's fault, for one node: its environment, then ``once`` or ``lasting``."""

    def __init__(self, tmp_path, thread: str) -> None:
        self.thread = thread
        self.target = THREADS[thread]
        self.trigger = str(tmp_path / "inject-{}".format(thread))

    def env(self, base: Dict[str, str]) -> Dict[str, str]:
        env = dict(base)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (INJECTOR, env.get("PYTHONPATH")) if p)
        env["MCTRL_INJECT"] = "{}:{}".format(self.target, self.trigger)
        return env

    def once(self, timeout: float = 10.0) -> bool:
        """One fault; True once the method has failed (the trigger is used up)."""
        self._write("once")
        return wait_until(lambda: not os.path.exists(self.trigger), timeout)

    def lasting(self) -> None:
        """Every call fails from now on."""
        self._write("lasting")

    def _write(self, mode: str) -> None:
        tmp = self.trigger + ".new"
        with open(tmp, "w") as f:
            f.write(mode)
        os.replace(tmp, self.trigger)     # whole, or not there: the method reads it

    @property
    def logged(self) -> str:
        """What the node's log says of the injected fault."""
        return "InjectedFault: injected into {}".format(self.target.split(":")[1])


#: How soon a node must be back to work after one fault, and on a stop after a lasting
#: one (s): the issue's bounds, not timing figures (those are the bench's).
BACK_WITHIN = 2.0
STOPPED_WITHIN = 1.5


def commanded(emu, rpm: int, since: float) -> bool:
    """A frame driving both sides at ``rpm`` reached the wire after ``since``."""
    return any(c.left_rpm == rpm and c.right_rpm == rpm for c in emu.commands_since(since))


def one_fault_then_obeyed(emu, inj: Injection, set_rpm) -> None:
    """Driving at 150 RPM, one fault; then a new speed (250) is on the wire within
    ``BACK_WITHIN``. ``set_rpm(rpm)`` changes what the test's commander sends."""
    import time
    set_rpm(150)
    assert emu.wait_for(lambda: commanded(emu, 150, 0.0), 10.0)
    assert inj.once(), "the injected method was never called"
    t = time.monotonic()
    set_rpm(250)
    assert emu.wait_for(lambda: commanded(emu, 250, t), BACK_WITHIN)


def lasting_fault_stops(emu, inj: Injection, set_rpm) -> float:
    """Driving at 150 RPM, a lasting fault: the first stop frame after it is on the wire
    within ``STOPPED_WITHIN``, and no frame after it drives. Returns when it started."""
    import time
    set_rpm(150)
    assert emu.wait_for(lambda: commanded(emu, 150, 0.0), 10.0)
    t = time.monotonic()
    inj.lasting()
    assert emu.wait_for(lambda: any(c.command.is_stop for c in emu.received_since(t)), 5.0)
    first = next(c.time for c in emu.received_since(t) if c.command.is_stop)
    assert first - t <= STOPPED_WITHIN, first - t
    set_rpm(300)     # refused: an internal fault obeys nothing
    assert holds_for(lambda: all(c.command.is_stop for c in emu.received_since(first)),
                     0.5), [c.command for c in emu.received_since(first)][:5]
    return t


def said_and_alive(node, inj: Injection) -> None:
    """The node logged the injected fault with its traceback, and runs on."""
    log = node.log()
    assert "internal fault in " in log and inj.logged in log, log
    assert "Traceback" in log and node.proc.poll() is None


def exited_for_the_fault(node, emu) -> None:
    """The node exited 1 for a lasting fault, its last frame a stop, and said why."""
    assert node.proc.returncode == 1, node.log()
    assert emu.last_command().is_stop
    assert "exiting for an internal fault" in node.log()
