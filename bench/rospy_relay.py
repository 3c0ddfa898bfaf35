#!/usr/bin/env python3
"""The bare relay: a command's frame on the wire, nothing else, for the benchmark to compare.

``rospy_relay.py PORT``: subscribe /CtrlCmd and write each command's frame at once; no
keepalive, no reading, no topic out. No driver should run like this (the controller
stops 500 ms after the last frame): it is the least any rospy driver's command path can
take, so the node's /CtrlCmd -> wire latency over it is what everything else costs.
"""
from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rospy  # noqa: E402
from floor_io import Lean  # noqa: E402

from dgvmsg.msg import DriverVelocity  # noqa: E402
from mctrl_node.core import protocol  # noqa: E402


def main() -> int:
    port = rospy.myargv(sys.argv)[1]
    rospy.init_node("MCtrlNode")
    lean = Lean(port, lambda _fb: None)      # not started: no keepalive, no reader
    rospy.Subscriber("CtrlCmd", DriverVelocity,
                     lambda m: lean.command((d.add, d.VRPM) for d in m.driver),
                     queue_size=1, tcp_nodelay=True)
    lean.send(protocol.stop_frame())         # a first frame: the bench waits for one
    rospy.loginfo("relay ready on %s", port)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
