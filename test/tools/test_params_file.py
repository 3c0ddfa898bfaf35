"""Parameter files written by ``--write``: only the measured values of the named node
change, every other byte stays, a broken file is refused, a crash loses nothing."""
from __future__ import annotations

import os
import shutil

import pytest
import yaml

from helpers import ROOT
from mctrl_node.common.parameters import file_parameters
from mctrl_node.tools import mctrl_tool
from mctrl_node.tools.cli import ToolError, settings_of
from mctrl_node.tools.params_file import ParamsError, ParamsFile, show

TWO_ROBOTS = """\
# two robots on one file
/robot1/MCtrlNode:
  ros__parameters:
    gear_ratio: 16.0
    left_dir: 1   # as wired
    feedback_length_bytes:
      - 45
      - 49
    # the rest are the defaults
/robot2/MCtrlNode:
    ros__parameters:
        gear_ratio: 20.0  # its 1:20 gearbox
        left_dir: -1
        feedback_length_bytes: [45, 49]
"""
MEASURED = {"gear_ratio": 19.9, "left_dir": -1, "feedback_length_bytes": [49],
            "swap_sides": True}


def written(tmp_path, text: str, node: str, params=MEASURED) -> str:
    path = tmp_path / "robots.yaml"
    path.write_text(text)
    doc = ParamsFile.read(str(path))
    doc.set(node, params, "calibrate")
    doc.check(node, params)
    doc.save()
    return path.read_text()


def test_two_robots_only_the_named_ones_values_change(tmp_path) -> None:
    out = written(tmp_path, TWO_ROBOTS, "/robot1/MCtrlNode")
    other = TWO_ROBOTS[TWO_ROBOTS.index("/robot2/"):]
    assert out.endswith(other)                                 # byte for byte
    assert out.startswith("# two robots on one file\n/robot1/MCtrlNode:\n")
    assert "# the rest are the defaults\n" in out and "as wired" in out
    path = str(tmp_path / "robots.yaml")
    one = file_parameters(path, "/robot1/MCtrlNode")
    assert one == {"gear_ratio": 19.9, "left_dir": -1, "feedback_length_bytes": [49],
                   "swap_sides": True}
    assert file_parameters(path, "/robot2/MCtrlNode") == {
        "gear_ratio": 20.0, "left_dir": -1, "feedback_length_bytes": [45, 49]}
    assert "gear_ratio: 19.9  # measured by mctrl-tool calibrate" in out
    assert "(was 16.0)" in out


def test_a_node_without_a_section_gets_its_own_at_the_end(tmp_path) -> None:
    out = written(tmp_path, TWO_ROBOTS, "robot3/MCtrlNode", {"gear_ratio": 18.0})
    assert out.startswith(TWO_ROBOTS)
    assert out[len(TWO_ROBOTS):].startswith("/robot3/MCtrlNode:\n  ros__parameters:\n")
    path = str(tmp_path / "robots.yaml")
    assert file_parameters(path, "/robot3/MCtrlNode") == {"gear_ratio": 18.0}


def test_the_any_node_section_when_the_file_has_no_other(tmp_path) -> None:
    text = open(os.path.join(ROOT, "config", "mctrl.ros2.yaml")).read()
    out = written(tmp_path, text, "/robot1/MCtrlNode")
    changed = [(a, b) for a, b in zip(text.splitlines(), out.splitlines()) if a != b]
    names = sorted(b.strip().split(":")[0] for _, b in changed)
    assert names == ["feedback_length_bytes", "gear_ratio", "left_dir", "swap_sides"], changed
    assert len(out.splitlines()) == len(text.splitlines())
    assert file_parameters(str(tmp_path / "robots.yaml"), "/robot1/MCtrlNode")["swap_sides"]


def test_a_ros1_file_keeps_every_line_it_did_not_measure(tmp_path) -> None:
    whole = open(os.path.join(ROOT, "config", "mctrl.yaml")).read()
    text = "".join(line for line in whole.splitlines(keepends=True)
                   if not line.startswith("odom_frame:"))
    out = written(tmp_path, text, "/MCtrlNode", {"gear_ratio": 19.9, "odom_frame": "od"})
    before, after = text.splitlines(), out.splitlines()
    assert len(after) == len(before) + 1 and after[-1].startswith("odom_frame: od  #")
    changed = [i for i, (a, b) in enumerate(zip(before, after)) if a != b]
    assert len(changed) == 1 and after[changed[0]].startswith("gear_ratio: 19.9  #")
    data = yaml.safe_load(out)
    assert data["gear_ratio"] == 19.9 and data["odom_frame"] == "od"


def test_a_second_measurement_replaces_the_mark_and_keeps_the_persons_comment(
        tmp_path) -> None:
    path = tmp_path / "r.yaml"
    path.write_text("gear_ratio: 16.0  # the vendor's sticker\n")
    for value in (19.9, 19.8):
        doc = ParamsFile.read(str(path))
        doc.set("/MCtrlNode", {"gear_ratio": value}, "calibrate")
        doc.save()
    line = path.read_text()
    assert line.count("measured by") == 1 and line.count("the vendor's sticker") == 1
    assert line.startswith("gear_ratio: 19.8  # measured by mctrl-tool calibrate")
    assert "(was 19.9); the vendor's sticker\n" in line


def test_a_later_section_that_would_win_is_refused(tmp_path) -> None:
    text = TWO_ROBOTS + "/**:\n  ros__parameters:\n    gear_ratio: 30.0\n"
    path = tmp_path / "robots.yaml"
    path.write_text(text)
    doc = ParamsFile.read(str(path))
    doc.set("/robot1/MCtrlNode", {"gear_ratio": 19.9}, "calibrate")
    with pytest.raises(ParamsError, match="gear_ratio = 30.0"):
        doc.check("/robot1/MCtrlNode", {"gear_ratio": 19.9})
    assert path.read_text() == text


def test_a_yaml_error_is_refused_with_its_line_and_column(tmp_path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("/**:\n  ros__parameters:\n    gear_ratio: [16.0\n    rate: 10.0\n")
    with pytest.raises(ParamsError, match=r"bad\.yaml:4:9: .*not changed"):
        ParamsFile.read(str(path))
    path.write_text("gear_ratio: 16.0\ngear_ratio: 17.0\n")
    with pytest.raises(ParamsError, match=r"bad\.yaml:2:1: "):
        ParamsFile.read(str(path))


def test_a_crash_while_writing_leaves_the_old_file_whole(tmp_path, monkeypatch) -> None:
    path = tmp_path / "robots.yaml"
    path.write_text(TWO_ROBOTS)
    os.chmod(str(path), 0o640)
    doc = ParamsFile.read(str(path))
    doc.set("/robot1/MCtrlNode", MEASURED, "calibrate")

    def crash(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError):
        doc.save()
    assert path.read_text() == TWO_ROBOTS
    assert os.listdir(str(tmp_path)) == ["robots.yaml"]          # no temporary left
    monkeypatch.undo()
    doc.save()
    assert os.stat(str(path)).st_mode & 0o777 == 0o640


@pytest.mark.parametrize("value, text", [(16.0, "16.0"), (19.91, "19.91"),
                                         (1e-5, "1.0e-05"), (2.5e-7, "2.5e-07"),
                                         (True, "true"), ([45], "[45]"), (3, "3")])
def test_values_are_written_as_the_node_reads_them(value, text) -> None:
    assert show(value) == text
    assert yaml.safe_load(text) == value and type(yaml.safe_load(text)) is type(value)


def test_parameters_are_taken_anywhere_on_the_line() -> None:
    after = mctrl_tool.parse_args(["calibrate", "/dev/x", "--umbmark",
                                   "wheel_separation_multiplier:=1.25", "--runs", "2"])
    before = mctrl_tool.parse_args(["calibrate", "/dev/x", "wheel_separation_multiplier:=1.25",
                                    "--umbmark", "--runs", "2"])
    assert vars(after) == vars(before)
    assert after.set == ["wheel_separation_multiplier:=1.25"] and after.umbmark
    try:                # argparse before 3.12 refuses it; 3.13 takes it as a positional
        stray = mctrl_tool.parse_args(["calibrate", "/dev/x", "--umbmark", "stray"])
    except SystemExit:
        pass
    else:
        with pytest.raises(ToolError, match="expected NAME:=VALUE"):
            settings_of(stray)
    with pytest.raises(SystemExit):
        mctrl_tool.parse_args(["stop", "/dev/x", "gear_ratio:=3"])     # takes no parameters
    panel = mctrl_tool.parse_args(["panel", "/dev/x", "--baud", "9600", "swap_sides:=true"])
    assert panel.set == ["swap_sides:=true"] and panel.baud == 9600


def test_a_template_is_copied_and_left_alone(tmp_path) -> None:
    template = tmp_path / "template.yaml"
    shutil.copy(os.path.join(ROOT, "config", "mctrl.ros2.yaml"), str(template))
    before = template.read_text()
    target = tmp_path / "robot.yaml"
    doc = ParamsFile.read(str(target), str(template))
    doc.set("/MCtrlNode", {"gear_ratio": 19.9}, "commission")
    doc.save()
    assert template.read_text() == before and target.exists()
    assert file_parameters(str(target), "/MCtrlNode")["gear_ratio"] == 19.9


def test_the_notes_are_each_parameters_own_line_comment_for_its_node(tmp_path) -> None:
    path = tmp_path / "robots.yaml"
    path.write_text(TWO_ROBOTS)
    doc = ParamsFile.read(str(path))
    assert doc.notes("/robot1/MCtrlNode") == {"left_dir": "as wired"}
    assert doc.notes("/robot2/MCtrlNode") == {"gear_ratio": "its 1:20 gearbox"}
    ros1 = tmp_path / "mctrl.yaml"
    ros1.write_text("# the robot\ngear_ratio: 16.0  # the sticker\n# next\nrate: 10.0\n")
    assert ParamsFile.read(str(ros1)).notes("/MCtrlNode") == {"gear_ratio": "the sticker"}
