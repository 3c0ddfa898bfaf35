"""What holds the node's GIL, and so what a command arriving at a random moment waits
behind: py-spy samples the running node (``--gil``: only the thread holding the GIL is
recorded, ``--nonblocking``: the node is never paused), and each sample counts for the
node's function it was in. A cause's share is its samples over all sampling moments:
the chance that a command finds the GIL held by it.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from collections import Counter
from typing import Dict, Optional, Tuple

RATE = 1000              # samples/s

#: A sample's frame, as py-spy's raw format writes it: ``function (path:line)``.
FRAME = re.compile(r"^(?P<func>[^ ]+) \((?P<path>[^:]+)(?::\d+)?\)$")


def py_spy() -> Optional[str]:
    spy = shutil.which("py-spy") or os.path.join(os.path.dirname(sys.executable), "py-spy")
    return spy if os.path.exists(spy) else None


def record(pid: int, seconds: float, out: str) -> Optional[str]:
    """Sample ``pid`` for ``seconds`` into ``out`` (raw format); None, or why not."""
    spy = py_spy()
    if spy is None:
        return "no py-spy (make bench installs it into .venv)"
    cmd = [spy, "record", "--gil", "--nonblocking", "--threads", "--full-filenames", "--rate",
           str(RATE), "--duration", str(int(seconds)), "--format", "raw", "--output", out,
           "--pid", str(pid)]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=seconds + 60)
    except subprocess.TimeoutExpired:
        return "py-spy record did not end within {:g} s".format(seconds + 60)
    if res.returncode != 0 or not os.path.exists(out):
        lines = (res.stderr or res.stdout).strip().splitlines() or ["(no message)"]
        return "py-spy record failed: " + lines[-1]
    return None


def cause(stack: str) -> Tuple[str, str]:
    """A sample's thread name and cause: the module of the innermost frame of this
    repository's code, or the innermost frame's module when none is ours (rospy's own)."""
    head, _, rest = stack.partition(";")
    thread = head.partition(": ")[2] or head
    ours = last = ""
    for frame in rest.split(";"):
        f = FRAME.match(frame.strip())
        if f is None:
            continue
        path = f.group("path")
        last = os.path.splitext(os.path.basename(path))[0]
        if "mctrl_node" in path:
            inner = os.path.splitext(path.split("mctrl_node/")[-1])[0]
            ours = "mctrl_node." + inner.replace("/", ".")
    return thread, ours or last or "?"


def shares(raw: str, seconds: float) -> Dict[str, Dict[str, float]]:
    """Per thread, its causes' % of the time holding the GIL (``"all"``: the thread's),
    the busiest thread and cause first."""
    counts: Dict[str, Counter] = {}
    with open(raw) as f:
        for line in f:
            stack, _, n = line.rstrip("\n").rpartition(" ")
            if stack and n.isdigit():
                thread, why = cause(stack)
                counts.setdefault(thread, Counter())[why] += int(n)
    moments = RATE * seconds
    out: Dict[str, Dict[str, float]] = {}
    for thread, c in sorted(counts.items(), key=lambda kv: -sum(kv[1].values())):
        out[thread] = {"all": 100.0 * sum(c.values()) / moments}
        out[thread].update((why, 100.0 * n / moments) for why, n in c.most_common())
    return out
