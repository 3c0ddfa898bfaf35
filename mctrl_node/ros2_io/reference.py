"""A reference pose topic on ROS 2 for ``mctrl-tool calibrate --reference``."""
from __future__ import annotations

import threading
import time
from typing import List

import rclpy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor

from ..tools.pose_track import FIRST, TYPES, PoseTrack

CLASSES = {"nav_msgs/msg/Odometry": Odometry, "geometry_msgs/msg/PoseStamped": PoseStamped}


def pose_reference(topic: str) -> PoseTrack:
    """An rclpy node of its own reading ``topic`` (its type asked of the graph), spun by
    a daemon thread until the process ends."""
    rclpy.init()
    node = rclpy.create_node("mctrl_calibrate")
    end = time.monotonic() + FIRST
    kinds: List[str] = []
    while not kinds and time.monotonic() < end:
        kinds = [k for name, types in node.get_topic_names_and_types() if name == topic
                 for k in types]
        time.sleep(0.1)
    kind = next((CLASSES[k] for k in kinds if k in CLASSES), None)
    if kind is None:
        raise ValueError("{} must carry {}, not {}".format(topic, " or ".join(TYPES),
                                                          kinds or "nothing"))
    track = PoseTrack(topic)
    node.create_subscription(kind, topic, track.feed, 10)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    threading.Thread(target=executor.spin, name="mctrl-reference", daemon=True).start()
    return track
