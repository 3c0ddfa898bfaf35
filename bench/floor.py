#!/usr/bin/env python3
"""The lean rospy floor: the least a safe rospy driver does, for the benchmark to compare.

``floor.py PORT``: subscribe /CtrlCmd, encode with ``protocol`` and write the frame at
once; repeat the latest frame at 10 Hz (the keepalive every safe driver needs); read the
port as the node reads it (one select and one ``os.read`` per burst), parse with
``FeedbackParser`` and publish /DriverEncounterS. No timeout, no checks, no extras.
bench/twin.cpp is the same in C++.
"""
from __future__ import annotations

import os
import select
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rospy  # noqa: E402
import serial  # noqa: E402
from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402

from mctrl_node.core import chassis, protocol  # noqa: E402

KEEPALIVE = 1.0 / chassis.KEEPALIVE_RATE


def main() -> int:
    port = rospy.myargv(sys.argv)[1]
    rospy.init_node("MCtrlNode")
    ser = serial.Serial(port, protocol.BAUD_DEFAULT, timeout=0, write_timeout=0.2)
    fd = ser.fd
    lock = threading.Lock()
    latest = [protocol.stop_frame()]
    pub = rospy.Publisher("DriverEncounterS", EncounterV, queue_size=50)

    def send(frame: bytes) -> None:
        with lock:
            latest[0] = frame
            os.write(fd, frame)

    def on_cmd(msg: DriverVelocity) -> None:
        left = right = 0
        for d in msg.driver:
            if d.add == chassis.ADDR_LEFT:
                left = d.VRPM
            elif d.add == chassis.ADDR_RIGHT:
                right = d.VRPM
        send(protocol.encode_command(left, right))

    def keepalive() -> None:
        stop = threading.Event()
        while not rospy.is_shutdown() and not stop.wait(KEEPALIVE):
            send(latest[0])

    def reader() -> None:
        parser = protocol.FeedbackParser()
        while not rospy.is_shutdown():
            ready, _, _ = select.select([fd], [], [], 0.5)
            if not ready:
                continue
            for fb in parser.feed(os.read(fd, 4096)):
                stamp = rospy.Time.now()
                out = EncounterV()
                for addr, count, down in zip(chassis.WHEEL_ADDRS, fb.encoders, fb.driver_lost):
                    e = Encounter()
                    e.header.stamp = e.now = stamp
                    e.devadd, e.encounter, e.DrivStatus = addr, count, int(down)
                    out.cnt.append(e)
                pub.publish(out)

    rospy.Subscriber("CtrlCmd", DriverVelocity, on_cmd, queue_size=1, tcp_nodelay=True)
    for name, target in (("floor-keepalive", keepalive), ("floor-reader", reader)):
        threading.Thread(target=target, name=name, daemon=True).start()
    rospy.loginfo("floor ready on %s", port)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
