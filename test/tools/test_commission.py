"""``mctrl-tool commission`` against emulated chassis whose truth is not the manual's:
it finds each value, says what differs, and every way out ends in a stop frame."""
from __future__ import annotations

import json
import os
import signal
from typing import Optional

import pytest
import yaml

from helpers import LONG_ROS_FREE, wait_until
from mctrl_node.core.link import open_port
from mctrl_node.sim.emulator import Emulator
from mctrl_node.sim.truth import Truth
from seeded import WRONG, Made
from technician import Technician, eye

#: These drive the emulated chassis for a minute in real time: once per Python and OS
#: (make test, the 3.8 and Debian 13 legs), not again beside the ROS 2 node.
pytestmark = pytest.mark.skipif(os.environ.get("ROS_VERSION") == "2",
                                reason="ROS-free and run by the ROS 1 legs")


def commission(truth: Truth, tmp_path, *more: str):
    with Emulator(truth=truth) as emu:
        out = str(tmp_path / "c.json")
        tech = Technician(["commission", emu.path, "--json", out] + list(more), eye(truth))
        code = tech.wait()
        last = emu.last_command()
    with open(out) as f:
        return code, json.load(f), tech, last


@LONG_ROS_FREE
def test_finds_every_value_of_a_chassis_unlike_the_manual(seeded_commission: Made) -> None:
    got, tech = seeded_commission.json(), seeded_commission
    assert tech.code == 1, tech.transcript                # differs from the defaults
    params, measured = got["params"], got["measured"]
    assert params["feedback_length_bytes"] == [0x31]
    assert params["swap_sides"] is True
    assert (params["left_dir"], params["right_dir"]) == (1, -1)
    for wheel, cpr in measured["counts_per_motor_rev"].items():
        assert cpr == pytest.approx(WRONG.counts_per_motor_rev(0), rel=0.005), wheel
    # gear from the configured 0.26 m and 1 mm per count: half of 20 (calibrate settles it)
    assert params["gear_ratio"] == pytest.approx(10.0, rel=0.005)
    assert measured["feedback_hz"] == pytest.approx(20.0, rel=0.02)
    assert measured["watchdog_s"] == pytest.approx(0.3, abs=1.0 / 20.0)
    for side in ("left", "right"):
        assert measured["deadband_rpm"][side] == pytest.approx(40.0, abs=10.0)
        assert measured["max_rpm"][side] == pytest.approx(300.0, rel=0.03)
    assert not got["problems"], got["problems"]
    assert tech.questions == 5                  # on blocks, then two per address
    assert any("gear_ratio" in d for d in got["differences"])


TWO_ROBOTS = """\
# two robots, one file
/robot1/MCtrlNode:
  ros__parameters:
    gear_ratio: 16.0   # the vendor's sticker
    left_dir: 1
/robot2/MCtrlNode:
    ros__parameters:
        gear_ratio: 20.0  # its 1:20 gearbox
        left_dir: -1
        swap_sides: true
"""


@LONG_ROS_FREE
def test_the_manuals_chassis_agrees_and_only_its_robots_section_is_written(tmp_path) -> None:
    target = tmp_path / "robots.yaml"
    target.write_text(TWO_ROBOTS)
    code, got, tech, _ = commission(Truth(inverted_encoders=("LB",)), tmp_path, "--yes",
                                    "--no-look", "-c", str(target), "--write", str(target),
                                    "--node", "/robot1/MCtrlNode")
    assert code == 1                                      # the inverted encoder
    assert got["problems"] and "LB" in got["problems"][0] and "A and B" in got["problems"][0]
    assert "swap_sides" not in got["params"] and not got["differences"]
    text = target.read_text()
    assert text.endswith(TWO_ROBOTS[TWO_ROBOTS.index("/robot2/"):])   # byte for byte
    written = yaml.safe_load(text)["/robot1/MCtrlNode"]["ros__parameters"]
    assert written["gear_ratio"] == pytest.approx(16.0, rel=0.005)
    assert written["feedback_length_bytes"] == [0x2D] and written["left_dir"] == 1
    assert "# measured by mctrl-tool commission" in text and "the vendor's sticker" in text
    assert "section /robot1/MCtrlNode" in tech.transcript


def test_a_write_file_with_a_yaml_error_is_refused_before_anything_moves(tmp_path) -> None:
    target = tmp_path / "robot.yaml"
    broken = "/**:\n  ros__parameters:\n    gear_ratio: [16.0\n    rate: 10.0\n"
    target.write_text(broken)
    with Emulator() as emu:
        tech = Technician(["commission", emu.path, "--yes", "--write", str(target)],
                          lambda q: "yes")
        assert tech.wait(30.0) == 2, tech.transcript
        assert not any(c.left_rpm or c.right_rpm for c in emu.commands_since(0.0))
    assert "robot.yaml:4:9" in tech.transcript and target.read_text() == broken


@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM", "SIGHUP", "EOF"])
def test_every_way_out_ends_in_a_stop_frame(how: str, tmp_path) -> None:
    with Emulator() as emu:
        def answer(question: str) -> Optional[str]:
            # EOF at the first look, while a side turns
            return None if how == "EOF" and "Address" in question else "yes"
        tech = Technician(["commission", emu.path], answer)
        assert wait_until(lambda: any(c.left_rpm or c.right_rpm
                                      for c in emu.commands_since(0.0)), 30.0)
        if how != "EOF":
            tech.signal(getattr(signal, how))
        assert tech.wait(30.0) == 3, tech.transcript
        assert "stop frame sent" in tech.transcript
        last = emu.last_command()
        assert last is not None and last.is_stop


def test_a_port_held_by_a_node_is_refused_with_its_sentence(tmp_path) -> None:
    with Emulator() as emu:
        held = open_port(emu.path)
        try:
            tech = Technician(["commission", emu.path, "--yes"], lambda q: "yes")
            assert tech.wait(30.0) == 2
        finally:
            held.close()
        assert "is in use by another program" in tech.transcript
        assert not any(c.left_rpm or c.right_rpm for c in emu.commands_since(0.0))


def test_usage_errors_exit_2(tmp_path) -> None:
    for args in (["commission", "/dev/null", "gear_ratioo:=3"],
                 ["commission", "/dev/null", "--max-rpm", "0"],
                 ["calibrate", "/dev/null", "--runs", "0"],
                 ["commission", "/dev/null", "--report", "/no-such-folder/r.html"]):
        assert Technician(args, lambda q: None).wait(30.0) == 2


@pytest.mark.parametrize("thread, target", [
    ("reader", "mctrl_node.tools.session:Session._on_frame"),
    ("writer", "mctrl_node.tools.session:Session._tick")])
def test_a_fault_in_the_tools_reader_or_writer_stops_and_exits_1(tmp_path, thread,
                                                                  target) -> None:
    """The first question asked, the tool's own thread breaks: a stop frame on the
    wire, exit status 1 with the error; nothing drives on."""
    from injection import Injection
    inj = Injection(tmp_path, thread)
    inj.target = target             # the tool's own thread, not the node's

    def answer(question: str) -> Optional[str]:
        inj.lasting()
        return "yes"
    with Emulator(truth=Truth()) as emu:
        tech = Technician(["commission", emu.path], answer, env=inj.env(dict(os.environ)))
        code = tech.wait(60.0)
        last = emu.last_command()
    assert code == 1, tech.transcript
    assert last is not None and last.is_stop
    assert "internal fault in the {}".format("serial reader" if thread == "reader" else
                                              "frame writer") in tech.transcript
    assert "stop frame sent" in tech.transcript and "InjectedFault" in tech.transcript
