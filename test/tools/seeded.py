"""The chassis the tools' tests drive, and the seeded runs several of them read (made
once per test run by ``conftest``'s fixtures, whichever pytest-xdist worker asks first;
the others wait on a lock and read what it made)."""
from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path
from typing import Callable, NamedTuple, Tuple

import pytest

from helpers import ROOT
from mctrl_node.sim.truth import Truth

#: Different from the manual in every value commissioning measures.
WRONG = Truth(gear_ratio=20.0, mm_per_count=(0.5,) * 4, swap_sides=True,
              inverted_motors=(101,), length_byte=0x31, feedback_rate=20.0, watchdog=0.3,
              deadband=40.0)
#: A floor of known random errors (and the manual's chassis otherwise).
ROUGH = Truth(floor_travel_variance=1e-3, floor_turn_variance=5e-3, floor_seed=7)
FAST = ["--speed", "0.5", "--turn-rate", "1.0"]
#: What a report must show as text, never run: in a folder's name (the settings file's
#: and the port's), a YAML comment, and the robot's name (--node).
HOSTILE = '<script>alert("x")</script>"&'
NODE = '/robot"{}/MCtrlNode'.format(HOSTILE)


class Made(NamedTuple):
    """One seeded run: its folder (``run.json``, ``report.html``), status, transcript,
    and the number of questions it asked."""

    folder: Path
    code: int
    transcript: str
    questions: int

    def json(self) -> dict:
        with open(str(self.folder / "run.json")) as f:
            return json.load(f)


def shared(factory: pytest.TempPathFactory, name: str,
           make: Callable[[Path], Tuple[int, str, int]]) -> Made:
    """``make(folder)`` run once per test run (across xdist's workers), its result kept."""
    root = factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent
    folder = root / name
    with open(str(root / (name + ".lock")), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = folder / "made.json"
        if not done.exists():
            folder.mkdir(exist_ok=True)
            code, transcript, questions = make(folder)
            done.write_text(json.dumps([code, transcript, questions]))
        code, transcript, questions = json.loads(done.read_text())
    return Made(folder, code, transcript, questions)


def hostile_folder(folder: Path) -> Path:
    out = folder / "conf{}".format(HOSTILE.replace("/", "|"))
    out.mkdir(exist_ok=True)
    return out


def settings_file(folder: Path) -> str:
    """config/mctrl.yaml with a comment the report shows beside gear_ratio."""
    text = open(os.path.join(ROOT, "config", "mctrl.yaml"), encoding="utf-8").read()
    text = text.replace("\ngear_ratio: 16.0", "\ngear_ratio: 16.0  # sticker {}".format(
        HOSTILE), 1)
    assert HOSTILE in text
    path = hostile_folder(folder) / "robot.yaml"
    path.write_text(text)
    return str(path)


def outputs(folder: Path) -> list:
    return ["--json", str(folder / "run.json"), "--report", str(folder / "report.html")]


