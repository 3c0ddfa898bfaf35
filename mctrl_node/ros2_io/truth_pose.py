"""The emulated chassis' true pose as nav_msgs/msg/Odometry on ROS 2: a stand-in for
motion capture or a SLAM pose, for ``mctrl-tool calibrate --reference`` (``mctrl-sim
--pose-topic``)."""
from __future__ import annotations

from typing import Any, Callable

import rclpy
from nav_msgs.msg import Odometry

from ..sim.truth import PoseThread, pose_message


def pose_publisher(topic: str, pose: Callable[[], Any]) -> PoseThread:
    """An rclpy node of its own publishing ``pose()`` on ``topic`` (not yet started)."""
    rclpy.init()
    node = rclpy.create_node("mctrl_sim_truth")
    pub = node.create_publisher(Odometry, topic, 10)

    def publish() -> None:
        msg = pose_message(Odometry(), pose())
        msg.header.stamp = node.get_clock().now().to_msg()
        pub.publish(msg)

    def done() -> None:
        node.destroy_node()
        rclpy.try_shutdown()

    return PoseThread(publish, done)
