"""Each frame stamped with the time the controller sent it, on ROS 1, behind a USB
adapter with a 16 ms latency timer and with the node held up 0.15 s every second
(the bounds: ``honesty.check_stamps``)."""
from __future__ import annotations

import os
from typing import List, Tuple

from helpers import wait_until
from honesty import ADAPTER, check_stamps, held_drive
from mctrl_node.sim import emulator, harness
from processes import NodeProcess, up
from ros_messages import cmd


def test_stamps_are_the_controllers_not_the_readers(rosclient, roscore, tmp_path,
                                                     ctrl) -> None:
    from nav_msgs.msg import Odometry

    from dgvmsg.msg import EncounterV
    emu = emulator.Emulator(truth=ADAPTER, link_path=str(tmp_path / "tty")).start()
    node = NodeProcess(harness.spawn(["rosrun", "MCtrlNode", "MCtrlNode", emu.path, "115200",
                                      "1", "1"], roscore.env(), str(tmp_path / "node.log")),
                       str(tmp_path / "node.log"))
    frames: List[Tuple[float, Tuple[int, ...]]] = []
    odoms: List[float] = []
    subs = [rosclient.Subscriber("/DriverEncounterS", EncounterV, lambda m: frames.append(
                (m.cnt[0].header.stamp.to_sec(), tuple(e.encounter for e in m.cnt))),
                queue_size=1000),
            rosclient.Subscriber("/odom", Odometry, lambda m: odoms.append(
                m.header.stamp.to_sec()), queue_size=1000)]
    try:
        up(node, emu, ctrl)
        assert wait_until(lambda: len(frames) > 5 and len(odoms) > 5, 20.0), node.log()
        t0, holds = held_drive(os.getpgid(node.proc.pid),
                               lambda: cmd(ctrl, (100, 300), (101, 300)))
    finally:
        for sub in subs:
            sub.unregister()
        node.stop()
        emu.stop()
    check_stamps(frames, odoms, emu.made, t0, holds)
