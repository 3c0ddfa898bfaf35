"""mctrl-tool against the emulator, and its offline commands (no ROS)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from helpers import ROOT, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator, harness

TOOL = [sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool")]


def run(*args: str, timeout: float = 30.0) -> subprocess.CompletedProcess:
    return subprocess.run(TOOL + list(args), capture_output=True, text=True, timeout=timeout)


def test_encode_prints_the_manuals_frames() -> None:
    assert run("encode", "--rpm", "100", "100").stdout.strip() == \
        "66 AA 0B 03 05 00 64 00 64 00 00 00 00 EB"
    assert run("encode", "--rpm", "0", "0").stdout.strip() == \
        "66 AA 0B 03 00 00 00 00 00 00 00 00 00 1E"
    free = run("encode", "--rpm", "0", "50", "--free", "--no-bumpers").stdout.split()
    assert free[3:5] == ["00", "07"]


def test_decode_explains_both_kinds_of_frame() -> None:
    out = run("decode", "66", "AA", "0B", "03", "05", "FF", "9C", "00", "64", "00", "00", "00",
              "00", "22")
    assert out.returncode == 0
    assert "L_Speed    -100 RPM" in out.stdout and "checksum   0x22  ok" in out.stdout
    fb = p.encode_feedback(p.make_feedback((5, 6, 7, 8), soc=42, comm1=p.COMM1_RC | 2,
                                           obstacle=p.OBST_REAR, temperature=-7))
    out = run("decode", p.hexdump(fb))
    assert out.returncode == 0
    for needle in ("LF 5 RF 6 LB 7 RB 8", "42 %", "rear TRIGGERED", "lost: RF", "has control",
                   "-7 degC"):
        assert needle in out.stdout, needle


@pytest.mark.parametrize("args,needle", [
    (["decode", "66", "AA", "0B", "03", "05", "00", "64", "00", "64", "00", "00", "00", "00", "EC"],
     "WRONG"),
    (["decode", "12", "34"], "not a frame"),
    (["decode", "zz"], "not hex"),
    (["decode", "66", "AA", "0B"], "a control frame has 14"),
    (["drive", "/dev/ttyMCTRL-none", "--rpm", "1", "1"], "does not exist"),
    (["monitor", "/dev/ttyMCTRL-none"], "does not exist"),
])
def test_errors_are_one_clear_line(args, needle) -> None:
    out = run(*args)
    assert out.returncode == 1
    assert needle in out.stdout + out.stderr
    assert "Traceback" not in out.stderr


def test_usage_errors_exit_2() -> None:
    out = run("drive", "/dev/null", "--rpm", "fast", "1")
    assert out.returncode == 2 and "whole number" in out.stderr


def test_monitor_shows_decoded_feedback(emu: emulator.Emulator, tmp_path) -> None:
    emu.firmware.set_reported(soc=64, obstacle=p.OBST_FRONT)
    log = str(tmp_path / "monitor.log")
    proc = harness.spawn(TOOL + ["monitor", emu.path, "--for", "8"], dict(os.environ), log)
    lines = lambda: open(log).read().strip().splitlines()  # noqa: E731
    try:
        assert wait_until(lambda: any("bat 64%" in ln for ln in lines()), 5.0)
        emu.faults.corrupt_next(2, "checksum")      # the port is open: both reach the tool
        assert wait_until(lambda: "csum err 2" in lines()[-1], 5.0), lines()
        last = lines()[-1]
        assert "bump F-" in last and "fr/s" in last and "len err 0" in last
        assert last.endswith("motion: bumper_front"), last     # the reason line
        emu.firmware.set_reported(obstacle=0)
        emu.firmware.set_rc(True)
        assert wait_until(lambda: lines()[-1].endswith("motion: rc_override"), 5.0), lines()
        emu.firmware.set_rc(False)
        emu.faults.silent = True
        assert wait_until(lambda: lines()[-1].endswith("motion: no_feedback"), 5.0), lines()
        emu.faults.silent = False
        assert wait_until(lambda: lines()[-1].endswith("motion: can move"), 5.0), lines()
    finally:
        harness.stop_process(proc)
    assert proc.returncode == 0


def test_drive_sends_every_100_ms_then_stops(emu: emulator.Emulator) -> None:
    t0 = time.monotonic()
    out = run("drive", emu.path, "--rpm", "300", "-200", "--for", "1.0")
    assert out.returncode == 0, out.stderr
    cmds = emu.commands_since(t0)
    running = [c for c in cmds if (c.left_rpm, c.right_rpm) == (300, -200)]
    assert 8 <= len(running) <= 12
    assert cmds[-1].is_stop and "stop frame sent" in out.stdout


def test_drive_stops_on_ctrl_c(emu: emulator.Emulator, tmp_path) -> None:
    proc = harness.spawn(TOOL + ["drive", emu.path, "--rpm", "500", "500"], dict(os.environ),
                         str(tmp_path / "drive.log"))
    assert emu.wait_for(lambda: emu.last_command() is not None
                        and emu.last_command().left_rpm == 500, 10.0)
    os.killpg(proc.pid, signal.SIGINT)
    assert proc.wait(10) == 0
    assert emu.wait_for(lambda: emu.last_command().is_stop, 2.0)


def test_drive_stops_and_exits_1_when_its_reader_faults(emu: emulator.Emulator,
                                                        tmp_path) -> None:
    """A fault of the tool's own in the reader while driving: the stop frame, exit 1
    with the error, not a drive on blind."""
    from injection import Injection
    inj = Injection(tmp_path, "reader")
    inj.target = "mctrl_node.tools.feed:LatestFeedback.__call__"
    log = str(tmp_path / "drive.log")
    proc = harness.spawn(TOOL + ["drive", emu.path, "--rpm", "500", "500"],
                         inj.env(dict(os.environ)), log)
    assert emu.wait_for(lambda: emu.last_command() is not None
                        and emu.last_command().left_rpm == 500, 10.0)
    inj.lasting()
    assert proc.wait(10) == 1
    assert emu.last_command().is_stop
    said = open(log).read()
    assert "mctrl-tool drive: internal fault in the serial reader: " in said, said
    assert "(stop frame sent)" in said


def test_stop_command(emu: emulator.Emulator) -> None:
    out = run("stop", emu.path)
    assert out.returncode == 0 and "stop frame sent" in out.stdout
    assert emu.wait_for(lambda: emu.last_command() is not None and emu.last_command().is_stop, 2)


def test_a_busy_port_is_refused(emu: emulator.Emulator) -> None:
    import serial
    with serial.Serial(emu.path, 115200, exclusive=True):
        out = run("stop", emu.path)
    assert out.returncode == 1 and "in use by another program" in out.stderr


def test_plot_without_the_topics_says_so(tmp_path) -> None:
    bag = os.path.join(ROOT, "test", "ros", "bags", "ctrlcmd.bag")
    out = run("plot", bag, "-o", str(tmp_path / "x.png"))
    assert out.returncode == 1 and "has none of /odom" in out.stderr


CAPTURE = os.path.join(ROOT, "test", "ros", "captures", "drive.cap")


def test_decode_capture_flags_what_a_technician_looks_for() -> None:
    out = run("decode", "--capture", CAPTURE)
    assert out.returncode == 1                       # it holds a bad checksum
    lines = out.stdout.splitlines()
    assert "< 119 frames; 0 gaps, 2 resyncs, 1 bad checksums, 0 bad length bytes" in lines
    assert "> 60 frames; 0 gaps, 0 resyncs, 0 bad checksums, 0 bad length bytes" in lines
    assert any("RESYNC: 7 byte(s) skipped" in ln for ln in lines)
    assert any("BAD CHECKSUM" in ln for ln in lines)
    assert any(ln.split()[1:5] == [">", "control", "L", "+600"] for ln in lines)


def test_decode_capture_flags_a_gap_in_the_keepalive(tmp_path) -> None:
    from mctrl_node.core.capture import MAGIC, format_chunk
    path = tmp_path / "gap.cap"
    stop = p.stop_frame()
    path.write_text(MAGIC + "\n" + format_chunk(0.0, ">", stop) + format_chunk(0.1, ">", stop)
                    + format_chunk(0.75, ">", stop))
    out = run("decode", "--capture", str(path))
    assert out.returncode == 0
    assert "GAP: 650 ms without a frame in this direction (over the controller's 500 ms" \
        in out.stdout


def test_capture_records_the_controller_and_decode_reads_it(emu: emulator.Emulator,
                                                           tmp_path) -> None:
    path = str(tmp_path / "field.cap")
    emu.firmware.set_reported(soc=66)
    out = run("capture", emu.path, path, "--for", "1.0")
    assert out.returncode == 0, out.stderr
    assert "capturing {} to {}".format(emu.path, path) in out.stdout
    assert not emu.received                          # the tool sent nothing
    dec = run("decode", "--capture", path)
    assert dec.returncode == 0 and "bat 66%" in dec.stdout
    assert int(dec.stdout.split("< ")[-1].split()[0]) >= 10


def test_capture_errors_are_one_line(tmp_path) -> None:
    out = run("capture", "/dev/ttyMCTRL-none", str(tmp_path / "x.cap"))
    assert out.returncode == 1 and "does not exist" in out.stderr
    out = run("decode", "--capture", str(tmp_path / "none.cap"))
    assert out.returncode == 1 and "cannot read" in out.stderr and "Traceback" not in out.stderr
    out = run("decode")
    assert out.returncode == 1 and "--capture FILE" in out.stderr


# --- urdf -------------------------------------------------------------------------------
def test_urdf_is_the_same_model_from_either_parameter_file() -> None:
    ros1 = run("urdf", "--config", os.path.join(ROOT, "config", "mctrl.yaml"))
    ros2 = run("urdf", "-c", os.path.join(ROOT, "config", "mctrl.ros2.yaml"))
    bare = run("urdf")
    assert ros1.returncode == ros2.returncode == bare.returncode == 0, ros1.stderr + ros2.stderr
    assert ros1.stdout == ros2.stdout == bare.stdout
    assert '<robot name="fourdriver">' in bare.stdout


def test_urdf_takes_the_nodes_parameters_and_a_frame_prefix(tmp_path) -> None:
    conf = tmp_path / "mine.yaml"
    conf.write_text("wheel_separation: 0.64\nwheel_diameter: 0.3\n")
    out = run("urdf", "-c", str(conf), "_wheelbase:=0.6", "base_frame:=r1/base_link",
              "--frame-prefix=r1/", "-o", str(tmp_path / "m.urdf"))
    assert out.returncode == 0 and out.stdout == "", out.stderr
    text = (tmp_path / "m.urdf").read_text()
    assert '<origin xyz="0.3 0.32 0.15" rpy="0 0 0" />' in text
    assert '<link name="r1/base_link">' in text and '<child link="r1/front_left_wheel" />' in text
    check = run("urdf", "-c", str(conf), "--check", str(tmp_path / "m.urdf"))
    assert check.returncode == 0 and "agree" in check.stdout
    check = run("urdf", "--check", str(tmp_path / "m.urdf"))      # against the defaults
    assert check.returncode == 1
    assert "0.640 m from the other side, ~wheel_separation is 0.500 m" in check.stdout


@pytest.mark.parametrize("args, needle", [
    (["wheel_separaton:=0.5"], "unknown parameter 'wheel_separaton' (a typo?)"),
    (["wheel_diameter:=-1"], "~wheel_diameter must be > 0"),
    (["wheel_diameter"], "expected NAME:=VALUE"),
    (["-c", "/nonexistent.yaml"], "cannot read /nonexistent.yaml"),
    (["--check", "/nonexistent.urdf"], "cannot read /nonexistent.urdf"),
])
def test_urdf_mistakes_are_one_line(args, needle) -> None:
    out = run("urdf", *args)
    assert out.returncode == 1 and out.stdout == ""
    assert out.stderr.count("\n") == 1 and needle in out.stderr, out.stderr


def test_urdf_check_of_a_broken_model_is_one_line(tmp_path) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="x"><joint name="front_left_wheel_joint" type="continuous">'
                   '<origin xyz="0 0.25 x"/></joint></robot>')
    out = run("urdf", "--check", str(bad))
    assert out.returncode == 1 and out.stdout == "" and out.stderr.count("\n") == 1
    assert "bad.urdf has a number that is not one at joint front_left_wheel_joint" in out.stderr
    (tmp_path / "not.urdf").write_text("<robot")
    out = run("urdf", "--check", str(tmp_path / "not.urdf"))
    assert out.returncode == 1 and "not.urdf is not XML" in out.stderr


def test_urdf_refuses_a_file_with_a_typo(tmp_path) -> None:
    conf = tmp_path / "typo.yaml"
    conf.write_text("/**:\n  ros__parameters:\n    wheel_diamter: 0.3\n")
    out = run("urdf", "-c", str(conf))
    assert out.returncode == 1 and "unknown parameter wheel_diamter" in out.stderr
