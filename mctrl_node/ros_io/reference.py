"""A reference pose topic on ROS 1 for ``mctrl-tool calibrate --reference``."""
from __future__ import annotations

import rospy
import rostopic

from ..tools.pose_track import FIRST, TYPES, PoseTrack


def pose_reference(topic: str) -> PoseTrack:
    """A rospy node of its own reading ``topic`` (its type asked of the master)."""
    rospy.init_node("mctrl_calibrate", anonymous=True, disable_signals=True)
    kind, _, _ = rostopic.get_topic_class(topic, blocking=False)
    end = rospy.get_time() + FIRST
    while kind is None and rospy.get_time() < end:
        rospy.sleep(0.1)
        kind, _, _ = rostopic.get_topic_class(topic, blocking=False)
    if kind is None or kind._type not in TYPES:
        raise ValueError("{} must carry {}, not {}".format(topic, " or ".join(TYPES),
                                                          "nothing" if kind is None
                                                          else kind._type))
    track = PoseTrack(topic)
    rospy.Subscriber(topic, kind, track.feed, queue_size=10)
    return track
