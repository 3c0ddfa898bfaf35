"""`make report-figures`: the commissioning report docs/commissioning.md shows, made as a
technician makes one, from an emulated chassis unlike the manual (seeded, so the runs
are the same each time up to the machine's timing).

On blocks: `mctrl-tool commission` writes what it found into a new parameter file; on a
rough floor: `mctrl-tool calibrate -c` that file, with UMBmark and noise runs, writes
its findings over it. Each run's --json goes to OUT; then `mctrl-tool report` of the
two makes OUT/report.html, and each figure of it is OUT/<figure>.svg. The questions are
answered from the emulated chassis' truth (test/technician.py: a person's eyes and tape
measure). About five minutes of driving in real time.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from typing import List

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [ROOT, os.path.join(ROOT, "test")]

from mctrl_node.sim.emulator import Emulator  # noqa: E402
from mctrl_node.sim.truth import Truth  # noqa: E402
from mctrl_node.tools.run_figures import figures_of  # noqa: E402
from technician import Technician, eye, start_pose_answers  # noqa: E402

#: The chassis: a 1:20 gearbox, half a millimetre a count, the sides swapped and one
#: motor reversed, a left wheel 1 % larger, a skid of 1.6 and a floor of random errors.
CHASSIS = Truth(gear_ratio=20.0, mm_per_count=(0.5,) * 4, swap_sides=True,
                inverted_motors=(101,), length_byte=0x31, feedback_rate=20.0, deadband=40.0,
                skid=1.6, left_wheel_diameter=0.26 * 1.01, floor_travel_variance=5e-5,
                floor_turn_variance=2e-4, floor_seed=11)
NODE = "/robot1/MCtrlNode"
CALIBRATE = ["--umbmark", "--runs", "3", "--size", "2", "--pause", "0", "--noise", "8",
             "--noise-distance", "0.5", "--speed", "0.5", "--turn-rate", "1.0"]


def run(args: List[str], answers, timeout: float) -> None:
    tech = Technician(args, answers)
    code = tech.wait(timeout)
    if code not in (0, 1):
        sys.exit("{} ended {}:\n{}".format(" ".join(args[:1]), code, tech.transcript[-4000:]))
    print(tech.transcript.rsplit("\n\n", 1)[-1].strip())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="the folder (docs/report)")
    out = os.path.abspath(ap.parse_args().out)
    os.makedirs(out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="mctrl-report-")
    here = os.getcwd()
    try:
        # the runs in a folder of their own, named as a technician's would be
        os.chdir(work)
        shutil.copy(os.path.join(ROOT, "config", "mctrl.ros2.yaml"), "mctrl.ros2.yaml")
        with Emulator(truth=CHASSIS, link_path=os.path.join(work, "ttyUSB0")) as emu:
            run(["commission", "ttyUSB0", "--node", NODE, "-c", "mctrl.ros2.yaml",
                 "--write", "robot1.yaml", "--json", "commission.json"], eye(CHASSIS), 300.0)
            run(["calibrate", "ttyUSB0", "--yes", "--node", NODE, "-c", "robot1.yaml",
                 "--write", "robot1.yaml", "--json", "calibrate.json"] + CALIBRATE,
                start_pose_answers(emu), 1800.0)
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool"), "report",
                        "commission.json", "calibrate.json", "-o", "report.html"], check=True)
        for name in ("commission.json", "calibrate.json", "report.html", "robot1.yaml"):
            shutil.copy(name, os.path.join(out, name))
        for n, name in enumerate(("commission", "calibrate"), 1):
            with open(name + ".json") as f:
                doc = json.load(f)
            for fig in figures_of(doc, "run{}".format(n)):
                with open(os.path.join(out, fig.key.split("-", 1)[1] + ".svg"), "w") as f:
                    f.write(fig.svg)
    finally:
        os.chdir(here)
        shutil.rmtree(work, ignore_errors=True)
    print("wrote {}".format(", ".join(sorted(os.listdir(out)))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
