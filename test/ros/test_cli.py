"""The command line: the vendor's positional form, usage errors, no tracebacks."""
from __future__ import annotations

import subprocess
import time

import pytest

from helpers import wait_until
from mctrl_node.core import settings as n


@pytest.mark.parametrize("argv,port,baud,ldir,rdir", [
    (["MCtrlNode"], "/dev/ttyUSB0", 115200, 1, 1),
    (["MCtrlNode", "/dev/ttyUSB1"], "/dev/ttyUSB1", 115200, 1, 1),
    (["MCtrlNode", "/dev/ttyUSB1", "115200", "1", "1"], "/dev/ttyUSB1", 115200, 1, 1),
    (["MCtrlNode", "/dev/ttyS0", "57600", "-1", "0"], "/dev/ttyS0", 57600, -1, -1),
    (["MCtrlNode", "/dev/mctrl", "115200", "0", "1", "__name:=base", "__log:=/tmp/x.log",
      "_rate:=20"], "/dev/mctrl", 115200, -1, 1),
])
def test_positional_arguments(argv, port, baud, ldir, rdir) -> None:
    import rospy
    s = n.make_settings({}, n.positional(rospy.myargv(argv)))
    assert (s.port, s.baud, s.left_dir, s.right_dir) == (port, baud, ldir, rdir)


BAD_LINES = [
    ["/dev/ttyUSB0", "fast"],
    ["/dev/ttyUSB0", "-115200"],
    ["/dev/ttyUSB0", "115200", "2", "1"],
    ["/dev/ttyUSB0", "115200", "1", "yes"],
    ["/dev/ttyUSB0", "115200", "1", "1", "extra"],
    ["--port", "/dev/ttyUSB0"],
]


@pytest.mark.parametrize("args", BAD_LINES)
def test_bad_command_lines_exit_2_with_one_line(args) -> None:
    """No roscore needed: a bad command line fails before touching ROS."""
    t0 = time.monotonic()
    out = subprocess.run(["rosrun", "MCtrlNode", "MCtrlNode"] + args, capture_output=True,
                         text=True, timeout=30, env=_no_master_env())
    assert out.returncode == 2
    lines = [ln for ln in out.stderr.splitlines() if not ln.startswith("WARNING: Package name")]
    assert len(lines) == 1 and lines[0].startswith("MCtrlNode: ") and "usage:" in lines[0]
    assert "Traceback" not in out.stderr + out.stdout
    assert time.monotonic() - t0 < 20


def test_help() -> None:
    out = subprocess.run(["rosrun", "MCtrlNode", "MCtrlNode", "--help"], capture_output=True,
                         text=True, timeout=30, env=_no_master_env())
    assert out.returncode == 0 and out.stdout.startswith("usage: rosrun MCtrlNode MCtrlNode")


@pytest.mark.parametrize("param", ["_baud:=fast", "_rate:=0", "_left_dir:=5"])
def test_bad_private_parameter_exits_2(roscore, start_node, param) -> None:
    node = start_node("/dev/null-port", param)
    assert node.proc.wait(30) == 2
    log = node.log()
    assert "usage:" in log and "Traceback" not in log


def _no_master_env():
    import os
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:9/"   # nothing listens: must not be needed
    return env


def test_waits_for_the_master_then_starts(tmp_path, emu) -> None:
    from mctrl_node.sim import harness
    from mctrl_node.sim.roscore import RosCore
    core = RosCore(log_dir=str(tmp_path))
    proc = harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200", "1", "1"],
                         core.env(), str(tmp_path / "node.log"))
    try:
        log = lambda: open(str(tmp_path / "node.log")).read()  # noqa: E731
        assert wait_until(lambda: "waiting for the ROS master at " + core.uri in log(), 20.0)
        assert proc.poll() is None
        core.start()
        assert emu.wait_for(lambda: len(emu.received) > 0, 20.0), log()
        assert "Traceback" not in log()
    finally:
        harness.stop_process(proc)
        core.stop()

