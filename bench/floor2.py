#!/usr/bin/env python3
"""The lean rclpy floor: the least a safe ROS 2 driver does, for the benchmark to compare.

``floor2.py PORT [--ros-args ...]``: bench/floor.py on rclpy. Subscribe CtrlCmd, encode
with ``protocol`` and write the frame at once; repeat the latest frame at 10 Hz; read
the port with one select and one ``os.read`` per burst, parse, publish DriverEncounterS.
No timeout, no checks, no extras.
"""
from __future__ import annotations

import os
import select
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rclpy  # noqa: E402
import serial  # noqa: E402
from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402
from rclpy.utilities import remove_ros_args  # noqa: E402

from mctrl_node.core import chassis, protocol  # noqa: E402

KEEPALIVE = 1.0 / chassis.KEEPALIVE_RATE


def main() -> int:
    port = remove_ros_args(sys.argv)[1]
    rclpy.init()
    node = rclpy.create_node("MCtrlNode")
    ser = serial.Serial(port, protocol.BAUD_DEFAULT, timeout=0, write_timeout=0.2)
    fd = ser.fd
    lock = threading.Lock()
    latest = [protocol.stop_frame()]
    pub = node.create_publisher(EncounterV, "DriverEncounterS", 10)
    clock = node.get_clock()
    stop = threading.Event()

    def send(frame: bytes) -> None:
        with lock:
            latest[0] = frame
            os.write(fd, frame)

    def on_cmd(msg: DriverVelocity) -> None:
        left = right = 0
        for d in msg.driver:
            if d.add == chassis.ADDR_LEFT:
                left = d.vrpm
            elif d.add == chassis.ADDR_RIGHT:
                right = d.vrpm
        send(protocol.encode_command(left, right))

    def keepalive() -> None:
        while not stop.wait(KEEPALIVE):
            send(latest[0])

    def reader() -> None:
        parser = protocol.FeedbackParser()
        while not stop.is_set():
            ready, _, _ = select.select([fd], [], [], 0.5)
            if not ready:
                continue
            for fb in parser.feed(os.read(fd, 4096)):
                stamp = clock.now().to_msg()
                out = EncounterV()
                for addr, count, down in zip(chassis.WHEEL_ADDRS, fb.encoders, fb.driver_lost):
                    e = Encounter()
                    e.header.stamp = e.now = stamp
                    e.devadd, e.encounter, e.driv_status = addr, count, int(down)
                    out.cnt.append(e)
                pub.publish(out)

    node.create_subscription(DriverVelocity, "CtrlCmd", on_cmd, 1)
    for name, target in (("floor-keepalive", keepalive), ("floor-reader", reader)):
        threading.Thread(target=target, name=name, daemon=True).start()
    node.get_logger().info("floor ready on {}".format(port))
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        stop.set()
    return 0


if __name__ == "__main__":
    sys.exit(main())
