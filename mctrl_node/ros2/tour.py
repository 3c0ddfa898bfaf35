"""The tour of ``sim.tour`` published on ROS 2: ``ros2 run MCtrlNode mctrl-tour``."""
from __future__ import annotations

import sys
import time

from ..sim import tour


def main() -> int:
    import rclpy
    from geometry_msgs.msg import Twist
    from rclpy.executors import ExternalShutdownException
    rclpy.init(args=sys.argv)
    node = rclpy.create_node("mctrl_tour")
    pub = node.create_publisher(Twist, "cmd_vel", 1)
    start = time.monotonic()
    msg = Twist()

    def publish() -> None:
        msg.linear.x, msg.angular.z = tour.step(time.monotonic() - start)
        pub.publish(msg)

    node.create_timer(tour.PERIOD, publish)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
