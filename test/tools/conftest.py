"""The tools' tests' seeded emulator runs: a commission of a chassis unlike the manual
(a person's answers from its truth), and a short calibrate with UMBmark and noise runs on
a rough floor, each with its --json and --report, a settings file and a port in a folder
whose name, a YAML comment and --node hold markup (``seeded.HOSTILE``)."""
from __future__ import annotations

from pathlib import Path
from typing import Tuple

import pytest

from mctrl_node.sim.emulator import Emulator
from seeded import FAST, NODE, ROUGH, WRONG, Made, hostile_folder, outputs, settings_file, shared
from technician import Technician, eye, start_pose_answers


@pytest.fixture(scope="session")
def seeded_commission(tmp_path_factory: pytest.TempPathFactory) -> Made:
    def make(folder: Path) -> Tuple[int, str, int]:
        with Emulator(truth=WRONG) as emu:
            tech = Technician(["commission", emu.path, "-c", settings_file(folder),
                               "--node", NODE] + outputs(folder), eye(WRONG))
            code = tech.wait(300.0)
            last = emu.last_command()
        assert last is not None and last.is_stop
        return code, tech.transcript, len(tech.questions)
    return shared(tmp_path_factory, "seeded-commission", make)


@pytest.fixture(scope="session")
def seeded_calibrate(tmp_path_factory: pytest.TempPathFactory) -> Made:
    def make(folder: Path) -> Tuple[int, str, int]:
        port = str(hostile_folder(folder) / "ttyMCTRL")
        with Emulator(truth=ROUGH, link_path=port) as emu:
            tech = Technician(["calibrate", emu.path, "--yes", "--distance", "1", "--turns",
                               "1", "--umbmark", "--runs", "1", "--size", "0.5", "--pause",
                               "0", "--noise", "2", "--noise-distance", "0.5", "--node", NODE]
                              + FAST + outputs(folder), start_pose_answers(emu))
            code = tech.wait(400.0)
            last = emu.last_command()
        assert last is not None and last.is_stop
        return code, tech.transcript, len(tech.questions)
    return shared(tmp_path_factory, "seeded-calibrate", make)
