"""Each frame stamped with the time the controller sent it, on ROS 2: behind a USB
adapter with a 16 ms latency timer and with the node held up 0.15 s every second, the
stamps less the frames' true times spread over 4 ms at most (p1 to p99 under make soak,
p5 to p95 in make test), their median within 8 ms, strictly increasing, and odom's stamp
its frame's."""
from __future__ import annotations

import os
import time
from typing import List, Tuple

from helpers import wait_until
from honesty import ADAPTER, MEDIAN, SOAK, SPREAD, TAIL, Holder, spread, stamp_errors
from mctrl_node.sim import emulator
from processes import up
from ros2_helpers import command_publisher
from ros_messages import cmd

DRIVE_S = 30.0 if SOAK else 8.0
LEARNT = 3.0         # s after the start: the line is known (1 s) and refitted


def seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def test_stamps_are_the_controllers_not_the_readers(rcl, tmp_path, start_node2) -> None:
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    emu = emulator.Emulator(truth=ADAPTER, link_path=str(tmp_path / "tty")).start()
    frames: List[Tuple[float, Tuple[int, ...]]] = []
    odoms: List[float] = []
    subs = [rcl.node.create_subscription(EncounterV, "/DriverEncounterS", lambda m: frames.append(
                (seconds(m.cnt[0].header.stamp), tuple(e.encounter for e in m.cnt))), 1000),
            rcl.node.create_subscription(Odometry, "/odom", lambda m: odoms.append(
                seconds(m.header.stamp)), 1000)]
    holder = None
    try:
        pub = command_publisher(rcl)
        node = start_node2(emu.path, "115200", "1", "1")
        up(node, emu, pub)
        assert wait_until(lambda: len(frames) > 5 and len(odoms) > 5, 20.0), node.log()
        t0 = time.monotonic()
        holder = Holder(os.getpgid(node.proc.pid))
        end = t0 + DRIVE_S
        while time.monotonic() < end:
            cmd(pub, (100, 300), (101, 300))
            time.sleep(0.05)     # pacing: a commander at 20 Hz
    finally:
        if holder is not None:
            holder.stop()
        for sub in subs:
            rcl.node.destroy_subscription(sub)
        emu.stop()
    errors = stamp_errors(frames, emu.made, t0 + LEARNT)
    assert len(errors) > 0.8 * (DRIVE_S - LEARNT) * 20, len(errors)
    p1, median, p99 = spread(errors)
    print("stamp - true time: p{0:g} {1:.2f} ms, median {2:.2f} ms, p{3:g} {4:.2f} ms over "
          "{5} frames".format(TAIL, p1 * 1e3, median * 1e3, 100 - TAIL, p99 * 1e3, len(errors)))
    assert p99 - p1 <= SPREAD and abs(median) <= MEDIAN, (p1, median, p99)
    stamps = [s for s, _ in frames]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    assert set(odoms) <= set(stamps) and len(odoms) > 0.8 * len(stamps)
    assert holder.holds >= DRIVE_S - 2
