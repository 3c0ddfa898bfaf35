#!/usr/bin/env python3
"""The lean rclpy floor: the least a safe ROS 2 driver does, for the benchmark to compare.

``rclpy_floor.py PORT [--ros-args ...]``: bench/rospy_floor.py on rclpy. Subscribe CtrlCmd and
write the frame at once, repeat it at 10 Hz, read and parse the port (bench/floor_io.py)
and publish DriverEncounterS.
"""
from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rclpy  # noqa: E402
from floor_io import Lean, encounters  # noqa: E402
from rclpy.utilities import remove_ros_args  # noqa: E402

from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402
from mctrl_node.core import protocol  # noqa: E402


def main() -> int:
    port = remove_ros_args(sys.argv)[1]
    rclpy.init()
    node = rclpy.create_node("MCtrlNode")
    pub = node.create_publisher(EncounterV, "DriverEncounterS", 10)
    clock = node.get_clock()

    def publish(fb: protocol.Feedback) -> None:
        pub.publish(encounters(EncounterV, Encounter, fb, clock.now().to_msg(), "driv_status"))

    lean = Lean(port, publish)
    node.create_subscription(DriverVelocity, "CtrlCmd",
                             lambda m: lean.command((d.add, d.vrpm) for d in m.driver), 1)
    lean.start()
    node.get_logger().info("floor ready on {}".format(port))
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        lean.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
