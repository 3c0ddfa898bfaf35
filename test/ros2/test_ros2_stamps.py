"""Each frame stamped with the time the controller sent it, on ROS 2, behind a USB
adapter with a 16 ms latency timer and with the node held up 0.15 s every second
(the bounds: ``honesty.check_stamps``)."""
from __future__ import annotations

import os
from typing import List, Tuple

from helpers import wait_until
from honesty import ADAPTER, check_stamps, held_drive
from mctrl_node.sim import emulator
from processes import up
from ros2_helpers import command_publisher
from ros_messages import cmd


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
    try:
        pub = command_publisher(rcl)
        node = start_node2(emu.path, "115200", "1", "1")
        up(node, emu, pub)
        assert wait_until(lambda: len(frames) > 5 and len(odoms) > 5, 20.0), node.log()
        t0, holds = held_drive(os.getpgid(node.proc.pid),
                               lambda: cmd(pub, (100, 300), (101, 300)))
    finally:
        for sub in subs:
            rcl.node.destroy_subscription(sub)
        emu.stop()
    check_stamps(frames, odoms, emu.made, t0, holds)
