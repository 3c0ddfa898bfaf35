"""The node against a real roscore and the emulator, started exactly as the vendor does."""
from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from typing import List, Optional

import pytest

from helpers import ROOT, holds_for, wait_until
from processes import up
from ros_messages import cmd
from wire import frames_since, from_the_stop, sides_since

FORWARD_100 = "66 AA 0B 03 05 00 64 00 64 00 00 00 00 EB"
STOP = "66 AA 0B 03 00 00 00 00 00 00 00 00 00 1E"

# The manual's three forms (docs/vendor-interface.md), verbatim.
YAML_STOP = """driver:
- add: 100
  VRPM: 0
- add: 101
  VRPM: 0
"""
YAML_FORWARD = """driver:
- add: 100
  VRPM: 100
- add: 101
  VRPM: 100
"""
YAML_FULL = """driver:
- name: ''
  add: 100
  VRPM: 0
  Vspeed: 0.0
- name: ''
  add: 101
  VRPM: 0
  Vspeed: 0.0
"""


def rostopic_pub(env, yaml: str, *extra: str) -> "subprocess.Popen[bytes]":
    return subprocess.Popen(["rostopic", "pub"] + list(extra) +
                            ["/CtrlCmd", "dgvmsg/DriverVelocity", yaml], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)


# --- the vendor's workflow ----------------------------------------------------------------
def test_vendor_manual_commands_work_unchanged(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    env = roscore.env()
    out = subprocess.run(["rostopic", "type", "/CtrlCmd"], env=env, capture_output=True,
                         text=True, timeout=30)
    assert out.stdout.strip() == "dgvmsg/DriverVelocity"
    listed = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True,
                            timeout=30).stdout.split()
    assert "/CtrlCmd" in listed and "/DriverEncounterS" in listed
    for yaml, expect in ((YAML_FORWARD, FORWARD_100), (YAML_STOP, STOP), (YAML_FULL, STOP)):
        t0 = time.monotonic()
        pub = rostopic_pub(env, yaml, "-1")
        assert emu.wait_for(lambda: expect in frames_since(emu, t0)
                            and (expect != STOP or frames_since(emu, t0)[-1] == STOP), 20.0)
        assert pub.wait(30) == 0, pub.stderr.read()
    echo = subprocess.run(["rostopic", "echo", "-n", "1", "/DriverEncounterS"], env=env,
                          capture_output=True, text=True, timeout=30)
    assert "devadd: 103" in echo.stdout and "encounter:" in echo.stdout


def test_pub_once_moves_briefly_then_the_timeout_stops(roscore, emu, start_node, ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 100), (101, 100))
    assert emu.wait_for(lambda: FORWARD_100 in frames_since(emu, t0), 3.0)
    t_cmd = next(r.time for r in emu.received_since(t0) if r.command.left_rpm == 100)
    assert emu.wait_for(lambda: frames_since(emu, t_cmd)[-1] == STOP, 3.0)
    t_stop = next(r.time for r in emu.received_since(0.0) if r.time > t_cmd and r.command.is_stop)
    assert 0.4 <= t_stop - t_cmd <= 1.0          # ~cmd_timeout 0.5 s, generous bound
    # in wire order from the first stop: frames read in one go share a time, so the
    # frames "since t_stop" could hold the keepalives just before it
    assert emu.wait_for(lambda: len(from_the_stop(emu, t0)) >= 4, 3.0)
    assert set(from_the_stop(emu, t0)) == {STOP}


def test_pub_rate_10_drives_continuously(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    pub = rostopic_pub(roscore.env(), YAML_FORWARD, "-r", "10")
    try:
        assert emu.wait_for(lambda: emu.last_command() is not None
                            and emu.last_command().left_rpm == 100, 20.0)
        t0 = time.monotonic()
        assert holds_for(lambda: set(sides_since(emu, t0)) <= {(100, 100)}, 1.5)  # no stop
        assert set(sides_since(emu, t0)) == {(100, 100)}
        assert emu.firmware.watchdog_trips == 0
    finally:
        os.killpg(pub.pid, signal.SIGINT)
        pub.wait(10)
    assert emu.wait_for(lambda: emu.last_command().is_stop, 3.0)


def test_new_command_goes_to_the_wire_at_once(roscore, emu, start_node, ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_rate:=1.0")   # keepalive 1 s
    up(node, emu, ctrl)
    lat = []
    for i in range(20):
        rpm = 200 + i
        t0 = time.monotonic()
        cmd(ctrl, (100, rpm), (101, rpm))
        assert emu.wait_for(lambda: (rpm, rpm) in sides_since(emu, t0), 2.0)
        t_wire = next(r.time for r in emu.received_since(t0) if r.command.left_rpm == rpm)
        lat.append(t_wire - t0)
        time.sleep(0.02)   # pacing: the commander's next command 20 ms on
    lat.sort()
    # far below the 1 s keepalive period: sent on arrival, not at the next tick
    assert lat[len(lat) // 2] < 0.3, lat


def expected_python() -> str:
    """The Python the node must run on: MCTRL_EXPECT_PYTHON (the 3.8 leg sets it), else
    the system's /usr/bin/python3 that the default workspace is built with."""
    if os.environ.get("MCTRL_EXPECT_PYTHON"):
        return os.environ["MCTRL_EXPECT_PYTHON"]
    out = subprocess.run(["/usr/bin/python3", "-c", "import platform; "
                          "print(platform.python_version())"], capture_output=True, text=True)
    return out.stdout.strip()


def test_the_node_runs_on_the_expected_python(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    assert "; Python " + expected_python() in node.log(), node.log()


def test_keepalive_without_any_command(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    t0 = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t0)) >= 12, 5.0)   # ~10 Hz
    times = [r.time for r in emu.received_since(t0)]
    assert max(b - a for a, b in zip(times, times[1:])) < 0.5   # under the watchdog
    assert set(frames_since(emu, t0)) == {STOP}


@pytest.mark.parametrize("dirs,wire", [(("1", "1"), (100, -50)), (("-1", "1"), (-100, -50)),
                                       (("0", "-1"), (-100, 50)), (("1", "0"), (100, 50))])
def test_direction_arguments(roscore, emu, start_node, ctrl, dirs, wire) -> None:
    node = start_node(emu.path, "115200", *dirs)
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 100), (101, -50))
    assert emu.wait_for(lambda: wire in sides_since(emu, t0), 3.0), sides_since(emu, t0)


def test_clamping_one_side_messages_and_bad_addresses(roscore, emu, start_node, ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 5000), (101, -40000))
    assert emu.wait_for(lambda: (3500, -3500) in sides_since(emu, t0), 3.0)
    t1 = time.monotonic()
    cmd(ctrl, (101, 10))                                     # right side only
    assert emu.wait_for(lambda: (3500, 10) in sides_since(emu, t1), 3.0)
    t2 = time.monotonic()
    cmd(ctrl, (105, 999), (0, 999))                          # unknown addresses only
    assert wait_until(lambda: "ignoring address" in node.log(), 3.0)
    cmd(ctrl)                                                # empty driver list
    t3 = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t3)) >= 4, 3.0)
    assert set(sides_since(emu, t2)) == {(3500, 10)}
    assert "cmd_timeout is 0" in node.log()


def test_max_rpm_parameter(roscore, emu, start_node, ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_max_rpm:=1000")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 1500), (101, -3000))
    assert emu.wait_for(lambda: (1000, -1000) in sides_since(emu, t0), 3.0)


def test_feedback_is_published_one_message_per_frame(roscore, emu, start_node, rosclient) -> None:
    from dgvmsg.msg import EncounterV
    got: List[EncounterV] = []
    lock = threading.Lock()

    def on_msg(m: EncounterV) -> None:
        with lock:
            got.append(m)

    sub = rosclient.Subscriber("/DriverEncounterS", EncounterV, on_msg, queue_size=100)
    try:
        emu.firmware.set_reported(comm1=0b0110)
        emu.firmware.counts = [123.0, 2 ** 32 - 1.0, 42.0, 7.0]
        node = start_node(emu.path, "115200", "1", "1", "_frame_id:=chassis")
        up(node, emu)
        assert wait_until(lambda: len(got) > 5, 10.0)
        with lock:
            n0, f0 = len(got), emu.frames_sent
        assert wait_until(lambda: emu.frames_sent >= f0 + 20, 5.0)
        f1 = emu.frames_sent
        assert wait_until(lambda: len(got) >= n0 + (f1 - f0) - 2, 5.0)
        with lock:
            n1 = len(got)
            last = got[-1]
        assert abs((n1 - n0) - (f1 - f0)) <= 2          # one message per feedback frame
        assert [e.devadd for e in last.cnt] == [100, 101, 102, 103]
        assert [e.encounter for e in last.cnt] == [123, 2 ** 32 - 1, 42, 7]
        assert [e.DrivStatus for e in last.cnt] == [0, 1, 1, 0]
        e = last.cnt[0]
        assert e.header.frame_id == "chassis" and e.now == e.header.stamp
        assert abs((rosclient.Time.now() - e.now).to_sec()) < 2.0
        # garbage and broken frames on the line publish nothing bogus
        with lock:
            got.clear()
        emu.faults.corrupt_next(5, "checksum")
        emu.inject(b"\x88\xBB\x2D" + b"\x00" * 60)

        def all_true() -> bool:
            with lock:
                return all([c.encounter for c in m.cnt] == [123, 2 ** 32 - 1, 42, 7]
                           for m in got)
        assert holds_for(all_true, 0.6)
    finally:
        sub.unregister()


def test_warns_when_rc_takes_over_or_a_driver_is_lost(roscore, emu, start_node) -> None:
    node = start_node(emu.path, "115200", "1", "1")
    up(node, emu)
    emu.firmware.set_rc(True)
    assert wait_until(lambda: "RC transmitter has control of the chassis" in node.log(), 5.0)
    emu.firmware.set_reported(comm1=0b1000)
    assert wait_until(lambda: "RB lost communication" in node.log(), 5.0)


# --- stopping ------------------------------------------------------------------------------
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_stop_frame_on_exit_while_driving(roscore, emu, start_node, ctrl, sig) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 700), (101, 700))
    assert emu.wait_for(lambda: sides_since(emu, t0).count((700, 700)) >= 3, 3.0)  # driving
    assert node.stop(sig) == 0, node.log()
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)
    frames = sides_since(emu, t0)
    assert frames[-1] == (0, 0) and emu.last_command().is_stop
    last_run = max(i for i, f in enumerate(frames) if f == (700, 700))
    assert all(f == (0, 0) for f in frames[last_run + 1:])
    assert "Traceback" not in node.log()


def test_rosnode_kill_stops_the_robot(roscore, emu, start_node, ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 300), (101, 300))
    assert emu.wait_for(lambda: (300, 300) in sides_since(emu, t0), 3.0)
    subprocess.run(["rosnode", "kill", "/MCtrlNode"], env=roscore.env(), timeout=30,
                   capture_output=True)
    assert node.proc.wait(15) == 0
    assert emu.last_command().is_stop


def test_reconnect_keeps_the_wheels_at_zero_until_a_fresh_command(roscore, emu, start_node,
                                                                   ctrl) -> None:
    node = start_node(emu.path, "115200", "1", "1", "_cmd_timeout:=0")
    up(node, emu, ctrl)
    t0 = time.monotonic()
    cmd(ctrl, (100, 400), (101, 400))
    assert emu.wait_for(lambda: (400, 400) in sides_since(emu, t0), 3.0)
    emu.unplug()
    time.sleep(1.0)   # pacing: the adapter stays out for 1 s
    emu.replug()
    t_back = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t_back)) >= 5, 5.0), node.log()
    assert emu.commands_since(t_back)[0] is not None
    assert set(sides_since(emu, t_back)) == {(0, 0)}       # stale command not resumed
    t1 = time.monotonic()
    cmd(ctrl, (100, 50))
    assert emu.wait_for(lambda: (50, 0) in sides_since(emu, t1), 3.0)   # right stays 0
    assert node.proc.poll() is None


# --- launch files ------------------------------------------------------------------------------
@pytest.mark.parametrize("how", ["package", "path"])
def test_controller_test_launch(roscore, emu, tmp_path, how) -> None:
    target = ["MCtrlNode", "Controller-test.launch"] if how == "package" \
        else ["launch/Controller-test.launch"]
    log = open(str(tmp_path / "launch.log"), "wb")
    proc = subprocess.Popen(["roslaunch"] + target + ["port:=" + emu.path, "left_dir:=-1"],
                            env=roscore.env(), cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    log.close()
    try:
        assert emu.wait_for(lambda: len(emu.received) > 3, 30.0), \
            open(str(tmp_path / "launch.log")).read()
        pub = rostopic_pub(roscore.env(), YAML_FORWARD, "-1")
        assert emu.wait_for(lambda: emu.last_command().left_rpm == -100, 20.0)
        pub.wait(30)
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(30)
    assert emu.last_command().is_stop


def test_sim_launch_needs_no_hardware(roscore, tmp_path, rosclient) -> None:
    from dgvmsg.msg import EncounterV
    link = str(tmp_path / "simtty")
    log = open(str(tmp_path / "sim.log"), "wb")
    proc = subprocess.Popen(["roslaunch", "MCtrlNode", "sim.launch", "link:=" + link],
                            env=roscore.env(), stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    log.close()
    try:
        msg: Optional[EncounterV] = rosclient.wait_for_message("/DriverEncounterS", EncounterV, 30)
        assert len(msg.cnt) == 4
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(30)
    assert not os.path.lexists(link)
