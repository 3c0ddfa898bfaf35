"""The tour of ``sim.tour`` published on ROS 2: ``ros2 run MCtrlNode mctrl-tour``.

It publishes the type the node takes: ``enable_stamped_cmd_vel`` as the node reads it
(nav2's default of the distribution), TwistStamped stamped now when true.
"""
from __future__ import annotations

import sys
import time

from ..sim import tour


def main() -> int:
    if tour.wants_help(sys.argv):
        print(tour.USAGE.format("ros2 run", tour.SIDE))
        return 0
    import rclpy
    from geometry_msgs.msg import Twist, TwistStamped
    from rclpy.executors import ExternalShutdownException

    from ..common import parameters
    rclpy.init(args=sys.argv)
    node = rclpy.create_node("mctrl_tour")
    stamped = node.declare_parameter(parameters.STAMPED_CMD_VEL,
                                     parameters.stamped_by_default()).value
    pub = node.create_publisher(TwistStamped if stamped else Twist, "cmd_vel", 1)
    clock = tour.Clock()
    msg = TwistStamped() if stamped else Twist()
    twist = msg.twist if stamped else msg

    def publish() -> None:
        t = clock.elapsed(time.monotonic(), pub.get_subscription_count() > 0)
        if t is None:
            return
        twist.linear.x, twist.angular.z = tour.step(t)
        if stamped:
            msg.header.stamp = node.get_clock().now().to_msg()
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
