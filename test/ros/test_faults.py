"""Fault injection: each case asserts its criterion (the README's safety table).

``make test`` runs the fast sizes; ``make soak`` sets MCTRL_SOAK=1 for the long ones.
Bounds are generous: a busy 2-core machine must not make them flake.
"""
from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from typing import List, Tuple

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers import holds_for, send_until, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator, harness
from mctrl_node.sim.roscore import RosCore
from processes import node_rss_kib, up
from ros_messages import cmd
from slow_master import SlowMaster
from wire import matched_both_ways, seeded_stream, sides_since, unplug_while_driving

SOAK = os.environ.get("MCTRL_SOAK") == "1"
RUNS = 100 if SOAK else 10


def node_pid(node) -> int:
    """The python process behind rosrun (rosrun execs it, so the same pid)."""
    return node.proc.pid


# --- 1..4: streams ------------------------------------------------------------------------------
STREAM, STREAM_FRAMES = seeded_stream()


def test_random_stream_yields_exactly_the_embedded_frames() -> None:
    parser = p.FeedbackParser()
    assert parser.feed(STREAM) == STREAM_FRAMES
    st_ = parser.stats
    assert st_.frames == 1000
    assert st_.bytes_skipped == len(STREAM) - 1000 * p.FEEDBACK_LEN - parser.buffered


def _chunked(stream: bytes, sizes: List[int]) -> List[p.Feedback]:
    parser = p.FeedbackParser()
    out: List[p.Feedback] = []
    pos = i = 0
    while pos < len(stream):
        n = sizes[i % len(sizes)]
        out += parser.feed(stream[pos:pos + n])
        pos += n
        i += 1
    return out


# The fast suite cuts the first 256 KiB (and every frame in it); soak cuts all 2 MiB.
_PREFIX = STREAM if SOAK else STREAM[:256 * 1024]
_PREFIX_FRAMES = p.FeedbackParser().feed(_PREFIX)


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          derandomize=True)
@given(st.lists(st.integers(64 if not SOAK else 1, 4096), min_size=1, max_size=16))
def test_any_chunking_gives_the_same_frames(sizes: List[int]) -> None:
    assert _chunked(_PREFIX, sizes) == _PREFIX_FRAMES


@pytest.mark.parametrize("sizes", [[1], [2, 3], [51], [53], [4096], [7, 1, 300]])
def test_small_and_odd_chunkings_give_the_same_frames(sizes: List[int]) -> None:
    stream = STREAM[:64 * 1024]
    assert _chunked(stream, sizes) == p.FeedbackParser().feed(stream)


def test_the_node_publishes_exactly_the_embedded_frames(rosclient, emu, start_node) -> None:
    """1: the 2 MiB stream through the node: the 1000 frames are published bit-exact, and
    its counters match what the reference parser counts on the same bytes."""
    from diagnostic_msgs.msg import DiagnosticArray

    from dgvmsg.msg import EncounterV
    got: List[Tuple[int, ...]] = []
    diag: List = []
    lock = threading.Lock()

    def on_msg(m) -> None:
        with lock:
            got.append(tuple(e.encounter for e in m.cnt) + tuple(e.DrivStatus for e in m.cnt))

    ref = p.FeedbackParser()
    ref.feed(STREAM)
    emu.faults.silent = True
    sub = rosclient.Subscriber("/DriverEncounterS", EncounterV, on_msg, queue_size=2000)
    dsub = rosclient.Subscriber("/diagnostics", DiagnosticArray, diag.append, queue_size=50)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: sub.get_num_connections() > 0, 10.0)
        probes = matched_both_ways(emu, lambda: len(got))
        with lock:
            got.clear()
        for i in range(0, len(STREAM), 4096):
            emu.inject(STREAM[i:i + 4096])
            time.sleep(0.002)   # pacing: ~2 MB/s, 180 times the line rate
        assert wait_until(lambda: len(got) >= 1000, 30.0), len(got)
        holds_for(lambda: len(got) <= 1000, 1.5)     # a message too many would show
        want = [fb.encoders + tuple(int(b) for b in fb.driver_lost) for fb in STREAM_FRAMES]
        with lock:
            assert got == want
        assert emu.bytes_dropped == 0

        def counters():
            for m in reversed(diag):
                for s in m.status:
                    if s.name.endswith("serial link"):
                        return {kv.key: kv.value for kv in s.values}
            return {}
        assert wait_until(lambda: counters().get("feedback frames") == str(1000 + probes), 5.0)
        c = counters()
        assert c["checksum errors"] == str(ref.stats.checksum_errors)
        assert c["rejected length bytes"] == str(ref.stats.length_errors)
        assert c["bytes skipped"] == str(ref.stats.bytes_skipped)
        assert c["resyncs"] == str(ref.stats.resyncs)
    finally:
        sub.unregister()
        dsub.unregister()


def test_broken_frames_through_the_node(rosclient, emu, start_node) -> None:
    """3 and 4: a valid frame inside a broken one and after a truncated one is kept;
    floods of 0x00, 0xFF, header bytes and 51/53-byte frames publish nothing."""
    from dgvmsg.msg import EncounterV
    got: List[int] = []
    emu.faults.silent = True
    sub = rosclient.Subscriber("/DriverEncounterS", EncounterV,
                               lambda m: got.append(m.cnt[0].encounter), queue_size=100)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu)
        assert wait_until(lambda: sub.get_num_connections() > 0, 10.0)
        matched_both_ways(emu, lambda: len(got))
        got.clear()
        frame = lambda n: p.encode_feedback(p.make_feedback((n, 0, 0, 0)))  # noqa: E731
        emu.inject(frame(1)[:20] + frame(2))              # valid inside a broken one
        emu.inject(frame(3)[:40])                          # truncated ...
        emu.inject(frame(4))                               # ... then a new header
        wrong = bytearray(frame(9))
        bad51 = bytes(wrong[:50]) + bytes((sum(wrong[:50]) & 0xFF,))
        bad53 = bytes(wrong[:51]) + b"\x00" + bytes(((sum(wrong[:51])) & 0xFF,))
        for flood in (b"\x00" * 10240, b"\xFF" * 10240, b"\x88" * 10240, b"\x88\xBB" * 5120,
                      bad51 * 200, bad53 * 200):
            emu.inject(flood)
            time.sleep(0.05)   # pacing: one flood after another, as a noisy line sends them
        emu.inject(b"\x00" * 60 + frame(5))
        assert wait_until(lambda: 5 in got, 5.0)
        holds_for(lambda: got == [2, 4, 5], 0.3)       # nothing after the last frame
        assert got == [2, 4, 5]
        assert node.proc.poll() is None and "Traceback" not in node.log()
    finally:
        sub.unregister()


# --- 6: out-of-range commands ----------------------------------------------------------------
def test_out_of_range_commands_are_clamped_never_wrapped(rosclient, emu, start_node) -> None:
    from geometry_msgs.msg import Twist

    from dgvmsg.msg import DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1)
    vel = rosclient.Publisher("/cmd_vel", Twist, queue_size=1)
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    up(node, emu, ctrl)
    try:
        for left, right, wire in ((2 ** 31 - 1, -(2 ** 31), (3500, -3500)),
                                  (32768, -32769, (3500, -3500)),      # just past int16
                                  (65536 + 100, 3501, (3500, 3500)),   # 100 if it wrapped
                                  (-(2 ** 31), 2 ** 31 - 1, (-3500, 3500))):
            t0 = time.monotonic()
            cmd(ctrl, (100, left), (101, right))
            assert emu.wait_for(lambda: wire in sides_since(emu, t0), 3.0), (left, right)
        assert wait_until(lambda: vel.get_num_connections() > 0, 10.0)
        t1 = time.monotonic()
        for bad in (float("nan"), float("inf")):
            t = Twist()
            t.linear.x = bad
            vel.publish(t)
        t_sent = time.monotonic()
        assert emu.wait_for(lambda: len(emu.commands_since(t_sent)) >= 4, 3.0)
        assert set(sides_since(emu, t1)) == {(-3500, 3500)}   # NaN/inf changed nothing
    finally:
        ctrl.unregister()
        vel.unregister()


# --- 7: the stop on exit, many times ----------------------------------------------------------
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_stop_on_exit_every_time(roscore, rosclient, tmp_path, sig) -> None:
    from dgvmsg.msg import DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1)
    failures = []
    emu = emulator.Emulator(link_path=str(tmp_path / "tty")).start()
    try:
        for run in range(RUNS):
            harness_node = harness.spawn(
                ["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200", "1", "1",
                 "_cmd_timeout:=0"], roscore.env(), str(tmp_path / "n{}.log".format(run)))
            try:
                assert emu.wait_for(lambda: len(emu.received) > 0, 20.0)
                rpm = 100 + run
                t0 = time.monotonic()
                assert send_until(lambda: cmd(ctrl, (100, rpm), (101, rpm)),
                                  lambda: (rpm, rpm) in sides_since(emu, t0), 10.0), \
                    "run {} never drove".format(run)
            finally:
                status = harness.stop_process(harness_node, sig, timeout=15.0)
            frames = sides_since(emu, t0)
            last_drive = max(i for i, f in enumerate(frames) if f == (rpm, rpm))
            after = frames[last_drive + 1:]
            if status != 0 or not after or any(f != (0, 0) for f in after) \
                    or not emu.last_command().is_stop:
                failures.append((run, status, after[-3:]))
            emu.received.clear()
    finally:
        ctrl.unregister()
        emu.stop()
    assert failures == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_in_a_call_to_the_master_at_start_up_still_ends_the_node(
        roscore, start_node, tmp_path, sig) -> None:
    """A signal while the node's start-up waits on the master (its registrations, each
    answer held 0.1 s here): rospy's own handler ran the shutdown on the main thread,
    inside that call, and waited forever for the master's lock the call held (the stop
    frame sent, the node never gone). Each start now ends, status 0, the stop frame last."""
    slow = SlowMaster(roscore.port, 0.1)
    env = dict(roscore.env(), ROS_MASTER_URI=slow.uri)
    emu = emulator.Emulator(link_path=str(tmp_path / "tty")).start()
    failures = []
    try:
        for run in range(4):
            node = start_node(emu.path, "115200", "1", "1", env=env)
            # the port open: the node subscribes and registers its services now, 0.1 s each
            logged = wait_until(lambda: "serial port" in node.log(), 30.0)
            time.sleep(0.05 * run)           # spread over those calls: a moment, not a wait
            status = node.stop(sig)
            last = emu.last_command()
            if not logged or status != 0 or last is None or not last.is_stop:
                failures.append((run, logged, status, last))
            emu.received.clear()
    finally:
        emu.stop()
        slow.close()
    assert failures == []


# --- 8: kill -9 ---------------------------------------------------------------------------------
def test_kill_9_the_controller_watchdog_stops_then_a_restart_resumes(roscore, emu, start_node,
                                                                    rosclient) -> None:
    from dgvmsg.msg import DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1)
    try:
        node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
        up(node, emu, ctrl)
        cmd(ctrl, (100, 800), (101, 800))
        assert emu.wait_for(lambda: emu.firmware.rpm[0] >= 800, 3.0)
        os.kill(node_pid(node), signal.SIGKILL)
        t_kill = time.monotonic()
        assert wait_until(lambda: emu.firmware.watchdog_trips == 1, 2.0)
        assert wait_until(lambda: emu.firmware.rpm == [0.0, 0.0], 2.0)
        assert time.monotonic() - t_kill < 1.5
        node2 = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
        t_new = time.monotonic()
        up(node2, emu, ctrl)
        assert set(sides_since(emu, t_new)) == {(0, 0)}      # a restart does not resume
        cmd(ctrl, (100, 200), (101, 200))
        assert emu.wait_for(lambda: emu.firmware.rpm[0] >= 200, 3.0)
    finally:
        ctrl.unregister()


# --- 9: unplug during motion ---------------------------------------------------------------------
def test_unplug_during_motion(roscore, emu, start_node, rosclient) -> None:
    from dgvmsg.msg import DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1)
    try:
        node = start_node(emu.path, "115200", "1", "1")
        up(node, emu, ctrl)
        unplug_while_driving(emu, lambda: cmd(ctrl, (100, 600), (101, 600)))
        t1 = time.monotonic()
        cmd(ctrl, (100, 300), (101, 300))
        assert emu.wait_for(lambda: (300, 300) in sides_since(emu, t1), 3.0)
        assert node.proc.poll() is None and "Traceback" not in node.log()
    finally:
        ctrl.unregister()


# --- 11: command flood ----------------------------------------------------------------------------
def test_command_flood_latest_wins_and_nothing_grows(roscore, emu, start_node,
                                                     rosclient) -> None:
    from dgvmsg.msg import DriverNode, DriverVelocity
    ctrl = rosclient.Publisher("/CtrlCmd", DriverVelocity, queue_size=1, tcp_nodelay=True)
    try:
        node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
        up(node, emu, ctrl)
        pid = node_pid(node)

        def probe_latency() -> float:
            t0 = time.monotonic()
            rpm = 1234 + int(t0 * 1000) % 1000
            cmd(ctrl, (100, rpm), (101, rpm))
            assert emu.wait_for(lambda: (rpm, rpm) in sides_since(emu, t0), 3.0)
            return min(r.time for r in emu.received_since(0.0)
                       if r.time >= t0 and r.command.left_rpm == rpm) - t0

        before = [probe_latency() for _ in range(5)]
        rss0 = node_rss_kib(pid)
        # a count, not a rate: a busy machine floods more slowly, and the test is the same
        for i in range(20000 if SOAK else 10000):
            cmd(ctrl, (100, i % 3000), (101, i % 3000))
            if i % 20 == 19:
                time.sleep(0.01)   # pacing: a flooding commander, at most ~2000 messages/s
        big = DriverVelocity(driver=[DriverNode(add=100 + (k % 2), VRPM=k % 3000)
                                     for k in range(10000)])
        big.driver[-2].VRPM, big.driver[-1].VRPM = 777, 888
        t_big = time.monotonic()
        for _ in range(20):
            ctrl.publish(big)
        assert emu.wait_for(lambda: (777, 888) in sides_since(emu, t_big), 5.0)
        after = [probe_latency() for _ in range(5)]
        rss1 = node_rss_kib(pid)
        assert sorted(after)[2] < 0.25 and sorted(after)[2] < sorted(before)[2] + 0.2
        assert rss1 - rss0 < 20 * 1024, (rss0, rss1)
        assert node.proc.poll() is None
    finally:
        ctrl.unregister()


# --- 12: the roscore dies while driving ---------------------------------------------------
def test_roscore_dies_while_driving(tmp_path) -> None:
    emu = emulator.Emulator(link_path=str(tmp_path / "tty")).start()
    core = RosCore(log_dir=str(tmp_path))
    core.start()
    env = core.env()
    node = harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200", "1", "1"],
                         env, str(tmp_path / "node.log"))
    yaml = "driver:\n- add: 100\n  VRPM: 250\n- add: 101\n  VRPM: 250\n"
    pub = harness.spawn(["rostopic", "pub", "-r", "10", "/CtrlCmd", "dgvmsg/DriverVelocity",
                         yaml], env, str(tmp_path / "pub.log"))
    log = lambda: open(str(tmp_path / "node.log")).read()  # noqa: E731
    try:
        assert emu.wait_for(lambda: emu.last_command() is not None
                            and emu.last_command().left_rpm == 250, 30.0), log()
        core.stop()                                           # the master dies
        t_dead = time.monotonic()
        assert emu.wait_for(lambda: len(emu.commands_since(t_dead)) >= 20, 5.0), log()
        assert node.poll() is None, log()
        frames = [r for r in emu.received_since(t_dead)]
        gaps = [b.time - a.time for a, b in zip(frames, frames[1:])]
        assert frames and max(gaps) < 0.5                     # keepalive goes on
        assert {(r.command.left_rpm, r.command.right_rpm) for r in frames} == {(250, 250)}
        t_quiet = time.monotonic()
        harness.stop_process(pub)                             # the publisher goes quiet
        assert emu.wait_for(lambda: emu.last_command().is_stop, 3.0)
        t_stop = min(r.time for r in emu.received_since(t_quiet) if r.command.is_stop)
        assert t_stop - t_quiet < 2.0                          # the command timeout
        core.start()                                          # a roscore comes back
        pub = harness.spawn(["rostopic", "pub", "-r", "10", "/CtrlCmd", "dgvmsg/DriverVelocity",
                             yaml.replace("250", "321")], env, str(tmp_path / "pub2.log"))
        assert emu.wait_for(lambda: emu.last_command().left_rpm == 321, 30.0), log()
        assert "Traceback" not in log()
    finally:
        harness.stop_process(pub)
        harness.stop_process(node)
        core.stop()
        emu.stop()
    assert emu.last_command().is_stop


# --- 13: a second node on the same port ---------------------------------------------------------
def test_second_node_on_the_same_port_fails_fast(roscore, emu, start_node) -> None:
    first = start_node(emu.path, "115200", "1", "1")
    up(first, emu)
    t0 = time.monotonic()
    second = start_node(emu.path, "115200", "1", "1")        # the very same command line
    assert second.proc.wait(20) == 1
    assert time.monotonic() - t0 < 15
    assert "in use by another program" in second.log() and "Traceback" not in second.log()
    n = len(emu.received)
    assert emu.wait_for(lambda: len(emu.received) > n + 5, 3.0)  # the first is unharmed
    assert first.proc.poll() is None
    out = subprocess.run(["rosnode", "list"], env=roscore.env(), capture_output=True, text=True,
                         timeout=30)
    assert "/MCtrlNode" in out.stdout.split()
