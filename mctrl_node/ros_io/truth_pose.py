"""The emulated chassis' true pose as nav_msgs/Odometry on ROS 1: a stand-in for motion
capture or a SLAM pose, for ``mctrl-tool calibrate --reference`` (``mctrl-sim
--pose-topic``)."""
from __future__ import annotations

from typing import Any, Callable

import rospy
from nav_msgs.msg import Odometry

from ..sim.truth import PoseThread, pose_message


def pose_publisher(topic: str, pose: Callable[[], Any]) -> PoseThread:
    """A rospy node of its own publishing ``pose()`` on ``topic`` (not yet started)."""
    rospy.init_node("mctrl_sim_truth", anonymous=True, disable_signals=True)
    pub = rospy.Publisher(topic, Odometry, queue_size=10)

    def publish() -> None:
        msg = pose_message(Odometry(), pose())
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)

    return PoseThread(publish, lambda: rospy.signal_shutdown("mctrl-sim stops"))
