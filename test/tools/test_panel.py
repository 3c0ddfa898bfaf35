"""mctrl-tool panel driven as a technician would: in tmux, keys in, screen out, against
the emulator. Every way out must leave a braked stop as the last frame."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from typing import Iterator, List, Optional

import pytest

from helpers import ROOT, holds_for, wait_until
from mctrl_node.common.driver import geometry_of
from mctrl_node.core import protocol as p
from mctrl_node.core.settings import Settings, make_settings
from mctrl_node.sim import emulator
from mctrl_node.tools.panel_model import DEADMAN, DriveControl, MotionView

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None,
                                reason="tmux missing: dev/setup.sh installs it")


class Tmux:
    """A tmux server of our own (its own socket) running the panel in one pane."""

    def __init__(self, tmp_path, port: str, width: int = 120, height: int = 40) -> None:
        self.socket = "mctrl-test-{}-{}".format(os.getpid(), id(self))
        self.cwd = str(tmp_path)
        cmd = "exec /usr/bin/python3 {} panel {}".format(
            os.path.join(ROOT, "scripts", "mctrl-tool"), port)
        self.tmux("new-session", "-d", "-s", "panel", "-x", str(width), "-y", str(height),
                  "-c", self.cwd, cmd)
        self.pid = int(self.tmux("list-panes", "-t", "panel", "-F", "#{pane_pid}").strip())

    def tmux(self, *args: str) -> str:
        out = subprocess.run(["tmux", "-L", self.socket] + list(args), capture_output=True,
                             text=True, timeout=10)
        return out.stdout

    def keys(self, *keys: str) -> None:
        self.tmux("send-keys", "-t", "panel", *keys)

    def screen(self) -> str:
        return self.tmux("capture-pane", "-p", "-t", "panel")

    def shows(self, text: str, timeout: float = 5.0) -> bool:
        return wait_until(lambda: text in self.screen(), timeout, step=0.05)

    def alive(self) -> bool:
        try:
            os.kill(self.pid, 0)
        except ProcessLookupError:
            return False
        return True

    def close(self) -> None:
        self.tmux("kill-server")


@pytest.fixture
def panel(emu: emulator.Emulator, tmp_path) -> Iterator[Tmux]:
    t = Tmux(tmp_path, emu.path)
    try:
        assert t.shows("link: connected"), t.screen()
        yield t
    finally:
        t.close()


def runs(cmds: List[p.Command]) -> List[p.Command]:
    return [c for c in cmds if c.left_state == p.MOTOR_RUN or c.right_state == p.MOTOR_RUN]


def test_the_screen_shows_what_the_controller_reports(emu, panel: Tmux) -> None:
    emu.firmware.set_reported(soc=73, temperature=-4, humidity=61, obstacle=p.OBST_REAR,
                              comm1=0b0010 | p.COMM1_RC, comm2=p.COMM2_BMS)
    assert panel.shows("73 %  39.2 V  -1.50 A (discharging)  12 cycles   BMS LOST")
    screen = panel.screen()
    for needle in ("-4 degC  61 % RH", "rear TRIGGERED", "RC HAS CONTROL", "frames/s"):
        assert needle in screen, screen
    assert "LOST" in screen.split("driver", 1)[1].split("\n", 1)[0]    # RF in the wheel row


def test_a_drive_key_reaches_the_wire_at_once_and_the_dead_man_stops(emu, panel) -> None:
    t0 = time.monotonic()
    panel.keys("Up")
    assert emu.wait_for(lambda: bool(runs(emu.commands_since(t0))), 2.0)
    first = next(r for r in emu.received_since(t0) if r.command.left_state == 1)
    assert (first.command.left_rpm, first.command.right_rpm) == (100, 100)
    assert first.time - t0 < 0.15
    assert emu.wait_for(lambda: bool(emu.commands_since(t0 + DEADMAN + 0.1)), 2.0)
    after = emu.received_since(t0 + DEADMAN + 0.1)
    assert after and all(r.command.is_stop for r in after)
    for key, want in (("Left", (-100, 100)), ("d", (100, -100)), ("x", (-100, -100))):
        t1 = time.monotonic()
        panel.keys(key)
        assert emu.wait_for(lambda: any((c.left_rpm, c.right_rpm) == want
                                        for c in emu.commands_since(t1)), 2.0), key


def test_steps_latch_and_keepalive(emu, panel) -> None:
    panel.keys("+", "l", "w")
    assert panel.shows("LATCHED (l)") and panel.shows("step 200 RPM")
    assert panel.shows("control   L  +200 R  +200  run / run")   # the sent line, decoded
    t0 = time.monotonic()
    assert emu.wait_for(lambda: bool(emu.commands_since(t0 + 1.0)), 3.0)
    held = emu.commands_since(t0 + 0.3)
    assert held and all((c.left_rpm, c.right_rpm) == (200, 200) for c in held)
    count = len(emu.commands_since(t0 + 0.3)) - len(emu.commands_since(t0 + 1.0))
    assert 5 <= count <= 9          # 10 Hz keepalive over 0.7 s, whatever the keyboard does
    panel.keys("Space")
    t1 = time.monotonic()
    assert emu.wait_for(lambda: any(c.is_stop for c in emu.commands_since(t1)), 1.0)
    panel.keys("b", "f")
    assert panel.shows("at rest: free (b)") and panel.shows("F off R on")
    t2 = time.monotonic()
    assert emu.wait_for(lambda: any(c.left_state == p.MOTOR_FREE and not c.front_bumper_enabled
                                    for c in emu.commands_since(t2)), 2.0)


def test_clear_and_save_the_data_log(emu, panel, tmp_path) -> None:
    assert wait_until(lambda: "data log (" in panel.screen() and
                      int(panel.screen().split("data log (")[1].split()[0]) > 20, 5.0)
    panel.keys("s")
    assert panel.shows("saved ")
    saved = [n for n in os.listdir(str(tmp_path)) if n.startswith("mctrl-panel-")]
    assert len(saved) == 1
    lines = open(os.path.join(str(tmp_path), saved[0])).read().splitlines()
    assert len(lines) > 20 and "feedback  enc" in lines[-1]
    before = int(panel.screen().split("data log (")[1].split()[0])
    panel.keys("c")
    assert panel.shows("data log cleared")
    assert int(panel.screen().split("data log (")[1].split()[0]) < before
    panel.keys("?")
    assert panel.shows("latched driving on / off")
    panel.keys("z")
    assert panel.shows("data log (")


@pytest.mark.parametrize("way", ["q", "C-c", "SIGTERM", "SIGHUP"])
def test_every_way_out_leaves_a_braked_stop_last(emu, panel, way: str) -> None:
    panel.keys("l", "Up")
    assert emu.wait_for(lambda: bool(runs(emu.commands_since(time.monotonic() - 0.2))), 2.0)
    if way == "SIGTERM":
        os.kill(panel.pid, signal.SIGTERM)
    elif way == "SIGHUP":
        panel.tmux("kill-session", "-t", "panel")     # the terminal goes away
    else:
        panel.keys(way)
    assert wait_until(lambda: not panel.alive(), 5.0), panel.screen()
    last = emu.last_command()
    assert last is not None and last.is_stop and last.left_state == p.MOTOR_STOP
    n = len(emu.received)
    assert holds_for(lambda: len(emu.received) == n, 0.3)   # nothing after the stop


def test_a_small_terminal_gets_one_line_and_resizing_redraws(emu, tmp_path) -> None:
    t = Tmux(tmp_path, emu.path, width=60, height=15)
    try:
        assert t.shows("terminal too small: the panel needs 80x24, this is 60x15"), t.screen()
        t.tmux("resize-window", "-t", "panel", "-x", "120", "-y", "40")
        assert t.shows("link: connected"), t.screen()
    finally:
        t.close()


def test_the_panel_reconnects_when_the_adapter_comes_back(emu, panel) -> None:
    emu.unplug()
    assert panel.shows("waiting for the port")
    emu.replug()
    assert panel.shows("link: connected", 5.0)


def test_drive_control_keys_without_a_terminal() -> None:
    ctl = DriveControl()
    assert ctl.command("up", 1.0) and not ctl.command("up", 1.1)   # a repeat changes nothing
    assert ctl.drive.frame(1.2, 0.0) == p.encode_command(100, 100)
    assert ctl.drive.frame(1.1 + DEADMAN, 0.0) == p.stop_frame()   # the dead-man
    ctl.toggle("latched")
    ctl.command("left", 2.0)
    assert ctl.drive.frame(60.0, 0.0) == p.encode_command(-100, 100)
    for _ in range(20):
        ctl.faster(True)
    assert ctl.step == 3000


def frames_with_lb_still(settings: Settings, rpm: int, start: float, count: int,
                         inverted_lb: bool = False):
    """Frames at 20 Hz of a chassis whose address-100 side turns at ``rpm`` motor RPM
    (the settings' directions applied), the wheel of encoder field LB still."""
    geo = geometry_of(settings)
    counts_per_s = geo.wheel_speed(rpm) * 1000.0 / settings.mm_per_count
    for k in range(count):
        t = start + 0.05 * k
        n = int(counts_per_s * 0.05 * k)
        left = settings.left_dir * n
        enc = (left, n * settings.right_dir, 0, n * settings.right_dir)
        yield t, p.make_feedback(tuple(e & 0xFFFFFFFF for e in enc))


def stall_time(ctl: DriveControl, view: MotionView, frames) -> Optional[float]:
    for t, fb in frames:
        ctl.command("up", t)
        ctl.drive.frame(t, 0.0)
        if view.on_frame(ctl.drive, fb, t) is not None:
            return t
    return None


def test_a_blocked_wheel_stalls_the_panels_drive_until_it_stops() -> None:
    """The panel runs the node's stall watch over its own commands: LB still while the
    left side is driven at 800 RPM stops the panel's frames; space clears it."""
    s = Settings()
    ctl, view = DriveControl(s), MotionView(s)
    for _ in range(4):
        ctl.faster(True)                                          # 800 RPM steps
    stalled_at = stall_time(ctl, view, frames_with_lb_still(s, ctl.step, 1.0, 40))
    assert stalled_at is not None and 1.95 <= stalled_at <= 2.1
    assert ctl.drive.frame(stalled_at, 0.0) == p.stop_frame()
    fb = p.make_feedback((0, 0, 0, 0))
    line = view.line(ctl.drive, fb, True, True, (True, True))
    assert line.startswith("CANNOT MOVE (stalled)") and "LB" in line and "space" in line
    ctl.command("up", stalled_at + 0.05)                          # refused: still stopped
    assert ctl.drive.frame(stalled_at + 0.05, 0.0) == p.stop_frame()
    ctl.command("stop", stalled_at + 0.1)                         # a zero command clears it
    assert view.line(ctl.drive, fb, True, True, (True, True)) == "can move"
    rc = p.make_feedback((0, 0, 0, 0), comm1=p.COMM1_RC)
    assert "rc_override" in view.line(ctl.drive, rc, True, True, (True, True))
    assert "no_link" in view.line(ctl.drive, fb, False, True, (True, True))
    assert "no_feedback" in view.line(ctl.drive, fb, True, False, (True, True))


@pytest.mark.parametrize("params", [{"left_dir": -1}, {"swap_sides": True},
                                    {"stall_rpm": 900.0}, {"stall_timeout": 0.0}])
def test_the_panel_judges_a_wheel_with_the_robots_settings(params) -> None:
    """The robot's directions, swap_sides and thresholds, as the node reads them: with
    ``left_dir`` -1 the following wheels count backwards and still follow; with the sides
    swapped the still LB is the right side's; above ``stall_rpm`` or with the rule off
    nothing stalls. The settings the node would have judge the same frames alike."""
    s = make_settings(params, {})
    ctl, view = DriveControl(s), MotionView(s)
    for _ in range(4):
        ctl.faster(True)
    got = stall_time(ctl, view, frames_with_lb_still(s, ctl.step, 1.0, 40))
    node = MotionWatchLike(s, ctl.step)
    expected = node.stall_time(frames_with_lb_still(s, ctl.step, 1.0, 40))
    assert got == expected
    if "stall_rpm" in params or "stall_timeout" in params:
        assert got is None
    else:
        assert got is not None and 1.95 <= got <= 2.1
        still = "RB" if s.swap_sides else "LB"
        sentence = view.stall.sentence(ctl.drive)
        assert "wheel(s) {} did not".format(still) in sentence, sentence


class MotionWatchLike:
    """The node's own parts on the same frames: its drive (``make_drive``), odometry and
    stall watch, commanded ``rpm`` on address 100 and 101 as a /CtrlCmd."""

    def __init__(self, s: Settings, rpm: int) -> None:
        self.rpm = rpm
        from mctrl_node.common.driver import make_drive
        from mctrl_node.core.odometry import Odometry
        from mctrl_node.core.stall import StallWatch
        self.drive = make_drive(s)
        self.odometry = Odometry(self.drive.geometry, left_dir=s.left_dir,
                                 right_dir=s.right_dir, max_rpm=s.max_rpm,
                                 swap_sides=s.swap_sides)
        self.watch = StallWatch(s.stall_rpm, s.stall_timeout)

    def stall_time(self, frames) -> Optional[float]:
        for t, fb in frames:
            self.drive.set_wheel_rpm(self.rpm, self.rpm, t)
            self.drive.frame(t, 0.0)
            self.odometry.update(fb.encoders, t)
            if self.watch.on_frame(t, self.drive, self.odometry) is not None:
                return t
        return None


def test_the_panel_shows_the_motion_line(emu, panel) -> None:
    assert panel.shows("motion     can move")
    emu.firmware.set_rc(True)
    assert panel.shows("CANNOT MOVE (rc_override)")
