#!/usr/bin/env python3
"""The latency floor: the least a rospy driver can do, for the benchmark to compare with.

``relay.py PORT``: subscribe /CtrlCmd, encode with ``protocol``, write to the port; read
the port, parse with ``FeedbackParser``, publish /DriverEncounterS. No keepalive, no
timeout, no checks: only the path every driver must take.
"""
from __future__ import annotations

import os
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rospy  # noqa: E402
import serial  # noqa: E402
from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402

from mctrl_node.core import protocol  # noqa: E402


def main() -> int:
    port = rospy.myargv(sys.argv)[1]
    rospy.init_node("MCtrlNode")
    ser = serial.Serial(port, 115200, timeout=0.05, write_timeout=0.2)
    lock = threading.Lock()
    pub = rospy.Publisher("DriverEncounterS", EncounterV, queue_size=50)

    def on_cmd(msg: DriverVelocity) -> None:
        left = right = 0
        for d in msg.driver:
            if d.add == 100:
                left = d.VRPM
            elif d.add == 101:
                right = d.VRPM
        with lock:
            ser.write(protocol.encode_command(left, right))

    def reader() -> None:
        parser = protocol.FeedbackParser()
        while not rospy.is_shutdown():
            data = ser.read(max(1, ser.in_waiting))
            for fb in parser.feed(data):
                stamp = rospy.Time.now()
                out = EncounterV()
                for addr, count in zip((100, 101, 102, 103), fb.encoders):
                    e = Encounter()
                    e.header.stamp = e.now = stamp
                    e.devadd, e.encounter = addr, count
                    out.cnt.append(e)
                pub.publish(out)

    rospy.Subscriber("CtrlCmd", DriverVelocity, on_cmd, queue_size=1, tcp_nodelay=True)
    threading.Thread(target=reader, daemon=True).start()
    rospy.loginfo("relay ready on %s", port)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
