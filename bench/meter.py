#!/usr/bin/env python3
"""A controller stand-in that only measures: ``meter.py SECONDS OUT.json``.

Its own process (sharing no GIL with the benchmark), at real-time priority when the
system allows it, so that what it measures is the node's timing, not its own. It opens
a pty, prints the slave's path, sends 20 Hz feedback, timestamps every control frame
it receives for SECONDS from the first one (a node slow to start on a busy machine does
not shorten the window; it has FIRST_FRAME_WAIT seconds to send that one), then writes
the times (time.monotonic()) to OUT.json.
"""
from __future__ import annotations

import json
import os
import select
import sys
import time
import tty
from typing import List

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from mctrl_node.core import protocol as p  # noqa: E402

FIRST_FRAME_WAIT = 60.0


def main() -> int:
    seconds, out = float(sys.argv[1]), sys.argv[2]
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
        priority = "SCHED_FIFO 10"
    except (OSError, AttributeError):
        priority = "normal"
    master, slave = os.openpty()
    tty.setraw(slave)
    os.set_blocking(master, False)
    print(os.ttyname(slave), flush=True)
    parser = p.CommandParser()
    times: List[float] = []
    feedback = p.encode_feedback(p.make_feedback((0, 0, 0, 0)))
    start = time.monotonic()
    next_fb = start
    while True:
        now = time.monotonic()
        if times:
            start, window = times[0], seconds
        else:
            window = FIRST_FRAME_WAIT
        if now - start >= window:
            break
        ready, _, _ = select.select([master], [], [], max(0.0, min(next_fb - now, 0.05)))
        if ready:
            try:
                data = os.read(master, 4096)
            except (BlockingIOError, OSError):
                data = b""
            t = time.monotonic()
            times += [t] * len(parser.feed(data))
        if time.monotonic() >= next_fb:
            try:
                os.write(master, feedback)
            except (BlockingIOError, OSError):
                pass
            next_fb += 0.05
    with open(out, "w") as f:
        json.dump({"priority": priority, "times": times}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
