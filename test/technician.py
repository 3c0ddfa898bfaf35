"""``mctrl-tool`` answered as a person at the robot would, from what the emulated chassis
truly did."""
from __future__ import annotations

import os
import re
import sys
import threading
from typing import Callable, Dict, List, Optional

from helpers import ROOT
from mctrl_node.sim import emulator
from mctrl_node.sim.truth import Truth


class Technician:
    """``mctrl-tool`` run as a person at the robot would: each question (a line ending
    in ``]: ``) answered by ``answer(question)`` from what the emulated chassis truly
    did. ``transcript`` is everything the tool printed."""

    def __init__(self, args: List[str], answer: Callable[[str], Optional[str]],
                 env: Optional[Dict[str, str]] = None) -> None:
        import subprocess
        self.answer = answer
        self.questions: List[str] = []
        self.transcript = ""
        self.proc = subprocess.Popen(
            [sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool")] + args,
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            text=True, bufsize=0, start_new_session=True, env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None and self.proc.stdin is not None
        line = ""
        while True:
            ch = self.proc.stdout.read(1)
            if not ch:
                return
            self.transcript += ch
            line = "" if ch == "\n" else line + ch
            if line.endswith("]: "):
                self.questions.append(line)
                reply = self.answer(line)
                if reply is None:               # hang up: EOF on the tool's stdin
                    self.proc.stdin.close()
                    continue
                try:
                    self.proc.stdin.write(reply + "\n")
                    self.proc.stdin.flush()
                except (BrokenPipeError, ValueError):
                    return

    def wait(self, timeout: float = 120.0) -> int:
        code = self.proc.wait(timeout)
        self._reader.join(5.0)
        return code

    def signal(self, sig: int) -> None:
        self.proc.send_signal(sig)


def start_pose_answers(emu: emulator.Emulator) -> Callable[[str], Optional[str]]:
    """Answers to calibrate's questions from the emulated chassis' true pose, each
    relative to where the robot stood when the step (or square) began."""
    import math
    start = [emu.firmware.pose]

    def answer(question: str) -> Optional[str]:
        pose, s = emu.firmware.pose, start[0]
        dx, dy = pose.x - s.x, pose.y - s.y
        if "[yes/no]" in question:
            return "yes"
        if "x [m]" in question:
            return "{:.4f}".format(dx * math.cos(s.theta) + dy * math.sin(s.theta))
        if "faces" in question:      # asked before the end point's x and y, from one start
            turned = pose.theta - s.theta
            return "{:.3f}".format(math.degrees(math.atan2(math.sin(turned), math.cos(turned))))
        start[0] = pose
        if "y [m]" in question:
            return "{:.4f}".format(-dx * math.sin(s.theta) + dy * math.cos(s.theta))
        if "[deg]" in question:
            return "{:.3f}".format(math.degrees(pose.theta - s.theta))
        return "{:.4f}".format(math.hypot(dx, dy))
    return answer


def eye(truth: Truth) -> Callable[[str], Optional[str]]:
    """A person looking at the turning side of this chassis."""
    def answer(question: str) -> Optional[str]:
        if "[yes/no]" not in question:
            return "0"
        m = re.search(r"Address (\d+)", question)
        if m is None:
            return "yes"                                     # on blocks: yes
        side = 0 if int(m.group(1)) == 100 else 1
        if "left side" in question:
            return "yes" if truth.physical_side(side) == 0 else "no"
        assert "forward" in question
        return "yes" if truth.motor_sign(side) > 0 else "no"
    return answer
