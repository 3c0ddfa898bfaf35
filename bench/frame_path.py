#!/usr/bin/env python3
"""What one feedback frame costs the node's Python, in process and warm:
``frame_path.py [--tree CLONE] [--frames N]``.

The ROS 1 node's frame path (``common.node.NodeCore._on_frame``: the frame clock, the
ROS time, the odometry and its covariance, the stall rule, the motion state, every
per-frame message refilled) with publishers that take the bytes and send nothing, so
the figure is the node's own work without the system calls and wakeups that
``ros1_bench.py`` measures around it. Frames come at 50 Hz with the arrival jitter of a
busy host, the wheels turning; CPU is ``time.thread_time`` over chunks of 2000 frames
(the best and the median chunk). ``--tree`` times another clone's node the same way
(a git worktree of the commit before a change) that has ``common.node.NodeCore``.
Needs rospy's message modules (``dev/rosenv``); no master.
"""
from __future__ import annotations

import argparse
import gc
import inspect
import json
import logging
import os
import random
import sys
import time
from typing import Any, Callable, Dict, List

CHUNK = 2000
RATE = 50.0          # frames/s
JITTER = 0.003       # s, each arrival's lateness at most


class Sink:
    """A publisher with one subscriber that sends nothing."""

    def publish(self, msg: Any) -> None:
        pass

    def get_num_connections(self) -> int:
        return 1

    def listened(self) -> bool:
        return True


def state_feed(s: Any, odometry: Any) -> Any:
    """``common.state.StateFeed`` with every topic listened to, on rospy's types."""
    from mctrl_node.common import messages, state, topics
    from mctrl_node.ros.state import TYPES
    names = [topics.ENCOUNTERS, topics.JOINTS, topics.ODOM, topics.TF, topics.BATTERY,
             topics.TEMPERATURE, topics.HUMIDITY] + [name for name, _ in messages.FLAGS]
    sinks = {name: Sink() for name in names}
    feed: Any = state.StateFeed     # its arguments differ by the clone's age
    if "odometry" in inspect.signature(feed).parameters:   # before the core owned frames
        return feed(s, odometry, TYPES, sinks, lambda pub: True)
    return feed(s, TYPES, sinks, lambda pub: True)


def frame_handler(s: Any) -> Callable[[Any, float], None]:
    """The clone's per-frame callback, its publishers made of ``Sink``s."""
    import rospy

    from mctrl_node.common import node
    from mctrl_node.common.status import OK
    log = logging.getLogger("frame_path")
    rospy.rostime.set_rostime_initialized(True)
    fields = node.Ways._fields
    given: Dict[str, Any] = {"info": log.info, "warn": log.warning, "link_log": log,
                             "now_ns": time.time_ns, "now": rospy.Time.now,
                             "wall": rospy.rostime.is_wallclock,
                             "stamp": lambda ns: rospy.Time(*divmod(ns, 10 ** 9))}
    core = node.NodeCore(s, None, None, node.Ways(**{k: v for k, v in given.items()
                                                    if k in fields}))
    core.attach(lambda c: node.Outputs(state_feed(c.settings, c.odometry),
                                       lambda m: None, lambda: None))
    core.schedule.level = OK               # the link is up: no wakeup of the schedule
    return core._on_frame


def frames(n: int) -> List[Any]:
    """``n`` frames of a robot driving forward and turning a little."""
    from mctrl_node.core import protocol
    out, counts = [], [0, 0, 0, 0]
    for _ in range(n):
        counts = [c + 37 + 5 * (k % 2) for k, c in enumerate(counts)]
        out.append(protocol.decode_feedback(protocol.encode_feedback(
            protocol.make_feedback(counts))))
    return out


def measure(n: int) -> List[float]:
    """Per-frame CPU of each chunk of ``CHUNK`` frames, us, sorted."""
    from mctrl_node.core.settings import Settings
    on_frame = frame_handler(Settings(port="/dev/null-frame-path"))
    rng = random.Random(1)
    t0 = time.monotonic()
    fbs = frames(n)
    reads = [t0 + i / RATE + rng.random() * JITTER for i in range(n)]
    gc.collect()
    chunks = []
    for start in range(0, n - CHUNK + 1, CHUNK):
        began = time.thread_time()
        for i in range(start, start + CHUNK):
            on_frame(fbs[i], reads[i])
        chunks.append((time.thread_time() - began) / CHUNK * 1e6)
    return sorted(chunks)


def main(argv: Any = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", default=os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))), help="the clone whose node is timed (this one)")
    ap.add_argument("--frames", type=int, default=40000, help="frames timed (40000)")
    ap.add_argument("--json", action="store_true",
                    help="print [best, median] in us, for ros1_bench.py")
    args = ap.parse_args(argv)
    if args.frames < CHUNK:
        ap.error("--frames: at least {}".format(CHUNK))
    sys.path.insert(0, os.path.abspath(args.tree))
    logging.disable(logging.CRITICAL)      # the frame clock's one line of its source
    chunks = measure(args.frames)
    if args.json:
        print(json.dumps([chunks[0], chunks[len(chunks) // 2]]))
        return 0
    print("frame path of {}: best {:.1f} us a frame, median {:.1f} us ({} frames)".format(
        args.tree, chunks[0], chunks[len(chunks) // 2], args.frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
