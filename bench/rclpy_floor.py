#!/usr/bin/env python3
"""The lean rclpy floor: the least a safe ROS 2 driver does, for the benchmark to compare.

``rclpy_floor.py PORT [--ros-args ...]``: bench/rospy_floor.py on rclpy. Subscribe CtrlCmd and
write the frame at once, repeat it at 10 Hz, read and parse the port (bench/floor_io.py)
and publish DriverEncounterS, odom and the odom -> base_link transform on /tf.
"""
from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import rclpy  # noqa: E402
from floor_io import Lean, Odometer, encounters, odometry  # noqa: E402
from geometry_msgs.msg import TransformStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.utilities import remove_ros_args  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

from dgvmsg.msg import DriverVelocity, Encounter, EncounterV  # noqa: E402
from mctrl_node.core import protocol  # noqa: E402


def main() -> int:
    port = remove_ros_args(sys.argv)[1]
    rclpy.init()
    node = rclpy.create_node("MCtrlNode")
    pub = node.create_publisher(EncounterV, "DriverEncounterS", 10)
    odom_pub = node.create_publisher(Odometry, "odom", 10)
    tf_pub = node.create_publisher(TFMessage, "/tf", 100)
    clock = node.get_clock()
    odometer = Odometer()

    def publish(fb: protocol.Feedback) -> None:
        now = clock.now()
        stamp = now.to_msg()
        pub.publish(encounters(EncounterV, Encounter, fb, stamp, "driv_status"))
        twist = odometer.step(fb, now.nanoseconds / 1e9)
        odom, tf = odometry((Odometry, TransformStamped, TFMessage), odometer.pose, twist, stamp)
        odom_pub.publish(odom)
        tf_pub.publish(tf)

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
