"""Captures and replays through the node: ~capture records both ways, a replayed capture
publishes what the original run published; the vendor's four-driver commander."""
from __future__ import annotations

import os
import subprocess
import threading
import time
from typing import List, Tuple

from helpers import ROOT, holds_for, send_until, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.core.capture import FROM_CONTROLLER, TO_CONTROLLER, load_capture
from mctrl_node.sim import emulator
from mctrl_node.sim.replay import Replay
from processes import up
from ros_messages import cmd
from wire import matched_both_ways, sides_since

CAPTURES = os.path.join(ROOT, "test", "ros", "captures")
Encounters = Tuple[int, int, int, int, str]


class EncounterLog:
    """Every /DriverEncounterS message as (LF, RF, LB, RB, DrivStatus bits)."""

    def __init__(self, rosclient) -> None:
        from dgvmsg.msg import EncounterV
        self.items: List[Encounters] = []
        self._lock = threading.Lock()
        self.sub = rosclient.Subscriber("/DriverEncounterS", EncounterV, self._cb,
                                        queue_size=1000)

    def _cb(self, msg) -> None:
        with self._lock:
            self.items.append(tuple(e.encounter for e in msg.cnt) +
                              ("".join(str(e.DrivStatus) for e in msg.cnt),))

    def take(self) -> List[Encounters]:
        with self._lock:
            return list(self.items)

    def clear(self) -> None:
        with self._lock:
            self.items.clear()


def frames_of(path: str) -> List[Encounters]:
    parser = p.FeedbackParser()
    out = []
    for chunk in load_capture(path):
        if chunk.direction == FROM_CONTROLLER:
            out += [fb.encoders + ("".join("1" if d else "0" for d in fb.driver_lost),)
                    for fb in parser.feed(chunk.data)]
    return out


def replay_through_node(path: str, rosclient, start_node, tmp_path, speed: float):
    """Start a node on a replaying emulator, play ``path`` once; the messages published."""
    replay = Replay(load_capture(path), speed=speed)
    emu = emulator.Emulator(link_path=str(tmp_path / "ttyREPLAY"), replay=replay).start()
    log = EncounterLog(rosclient)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: log.sub.get_num_connections() > 0, 10.0), node.log()
        matched_both_ways(emu, lambda: len(log.take()))
        log.clear()
        replay.start(time.monotonic())
        assert replay.done.wait(30.0)
        n = len(frames_of(path))
        assert wait_until(lambda: len(log.take()) >= n, 5.0), (len(log.take()), n)
        holds_for(lambda: len(log.take()) <= n, 0.2)    # a message too many would show
        return log.take(), emu, node
    finally:
        log.sub.unregister()
        emu.stop()


def test_the_committed_capture_replays_into_the_golden_sequence(rosclient, start_node,
                                                                tmp_path) -> None:
    with open(os.path.join(CAPTURES, "drive.golden")) as f:
        golden = [tuple(int(x) for x in ln.split()[:4]) + (ln.split()[5],)
                  for ln in f if ln.strip()]
    got, _, _ = replay_through_node(os.path.join(CAPTURES, "drive.cap"), rosclient,
                                    start_node, tmp_path, speed=3.0)
    assert got == golden


def test_the_committed_capture_is_what_its_generator_makes() -> None:
    import importlib.util
    spec = importlib.util.spec_from_file_location("make_capture",
                                                  os.path.join(CAPTURES, "make_capture.py"))
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    capture, golden = gen.build()
    assert open(os.path.join(CAPTURES, "drive.cap")).read() == capture, \
        "drive.cap is stale: run test/ros/captures/make_capture.py"
    assert open(os.path.join(CAPTURES, "drive.golden")).read() == golden


def test_a_run_captured_by_the_node_replays_to_the_same_messages(rosclient, emu, start_node,
                                                                 ctrl, tmp_path) -> None:
    path = str(tmp_path / "run.cap")
    log = EncounterLog(rosclient)
    try:
        node = start_node(emu.path, "115200", "1", "1", "_capture:=" + path)
        up(node, emu, ctrl)
        assert wait_until(lambda: log.sub.get_num_connections() > 0, 10.0)
        t0 = time.monotonic()
        for _ in range(15):
            cmd(ctrl, (100, 400), (101, 300))
            time.sleep(0.1)   # pacing: a commander at 10 Hz for 1.5 s, all of it captured
        assert (400, 300) in sides_since(emu, t0)
        assert node.stop() == 0
    finally:
        log.sub.unregister()
    original = log.take()
    chunks = load_capture(path)
    sent = [c for c in chunks if c.direction == TO_CONTROLLER]
    assert p.encode_command(400, 300) in [c.data for c in sent]
    assert sent[-1].data == p.stop_frame()           # the exit stop is captured too
    recorded = frames_of(path)
    assert len(original) > 20 and str(original)[1:-1] in str(recorded)   # a contiguous part
    replayed, _, _ = replay_through_node(path, rosclient, start_node, tmp_path, speed=2.0)
    assert replayed == recorded
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "mctrl-tool"),
                          "decode", "--capture", path], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0 and "control   L  +400 R  +300" in out.stdout, out.stderr


def test_the_vendors_four_driver_commander_drives_without_a_warning(roscore, emu, start_node,
                                                                    ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    assert send_until(lambda: cmd(ctrl, (100, 300), (102, 300), (101, 200), (103, 200)),
                      lambda: (300, 200) in sides_since(emu, t0), period=0.1)   # 10 Hz
    assert "CtrlCmd" not in node.log()
    cmd(ctrl, (102, 500), (103, 500))                   # back wheels only: no command
    t1 = time.monotonic()
    assert emu.wait_for(lambda: bool(emu.commands_since(t1 + 0.6)), 3.0)
    assert (500, 500) not in sides_since(emu, t1)
    cmd(ctrl, (100, 300), (102, 250), (101, 200), (103, 200))
    assert wait_until(lambda: "back wheel(s) [102] differ" in node.log(), 5.0), node.log()
    cmd(ctrl, (100, 300), (105, 1))
    assert wait_until(lambda: "ignoring address(es) [105]" in node.log(), 6.0), node.log()


def test_mctrl_sim_replays_a_capture_for_the_node(roscore, start_node, tmp_path) -> None:
    link = str(tmp_path / "ttyREPLAY")
    sim = subprocess.Popen(["/usr/bin/python3", os.path.join(ROOT, "scripts", "mctrl-sim"),
                            "--replay", os.path.join(CAPTURES, "drive.cap"), "--speed", "4",
                            "--link", link], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, start_new_session=True)
    try:
        assert sim.stdout.readline().strip() == link
        node = start_node(link, "115200", "1", "1")
        _, err = sim.communicate(timeout=30)
    finally:
        if sim.poll() is None:
            sim.kill()
    assert sim.returncode == 0, err
    assert "replay finished (121 chunks sent, 1 round(s))" in err
    assert "host -> controller: 60 frames in the capture" in err
    assert wait_until(lambda: "keepalive" in node.log(), 5.0)
