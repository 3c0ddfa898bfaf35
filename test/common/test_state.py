"""What each feedback frame publishes, without ROS: nothing is built for a topic nobody
reads (``/tf`` included), and a reader that appears later gets the very next frame."""
from __future__ import annotations

from typing import Any, List

from helpers import ROS2
from mctrl_node.common import messages, state
from mctrl_node.common.driver import make_drive
from mctrl_node.core import protocol as p
from mctrl_node.core.odometry import Odometry
from mctrl_node.core.settings import make_settings

PER_FRAME = (state.ENCOUNTERS, state.ODOM, state.TF, state.JOINTS)


def types() -> state.MessageTypes:
    """The message classes of the generation this suite runs on."""
    if ROS2:
        from mctrl_node.ros2.state import TYPES
    else:
        from mctrl_node.ros.state import TYPES
    return TYPES


class Counting:
    """A publisher that counts what it is handed, and says whether anybody reads it."""

    def __init__(self) -> None:
        self.sent: List[Any] = []
        self.readers = 0

    def publish(self, msg: Any) -> None:
        self.sent.append(msg)


class Frames:
    """Frames through the odometry, then the feed, as the node's frame path runs them."""

    def __init__(self, **params: Any) -> None:
        s = make_settings(params, {})
        self.topics = {name: Counting() for name in PER_FRAME + (
            state.BATTERY, state.TEMPERATURE, state.HUMIDITY)}
        self.topics.update({name: Counting() for name, _ in messages.FLAGS})
        self.odometry = Odometry(make_drive(s).geometry)
        self.feed = state.StateFeed(s, types(), self.topics, lambda pub: pub.readers > 0)

    def __call__(self, k: int, t: float) -> None:
        fb = frame(k)
        self.feed.on_frame(fb, t, 0, self.odometry.update(fb.encoders, t))


def frame(k: int) -> p.Feedback:
    return p.make_feedback((10 * k, 10 * k, 10 * k, 10 * k))


def decode(published: Any, cls: type) -> Any:
    """A published message back from its bytes, as a subscriber reads it."""
    if ROS2:
        from rclpy.serialization import deserialize_message
        return deserialize_message(published, cls)
    return cls().deserialize(published.data)


def test_no_reader_nothing_published_and_a_late_reader_gets_the_next_frame() -> None:
    run = Frames()
    topics = run.topics
    for k in range(5):
        run(k, 0.02 * k)
    assert all(not topics[name].sent for name in PER_FRAME), \
        {n: len(topics[n].sent) for n in PER_FRAME}
    for name in PER_FRAME:
        topics[name].readers = 1
    run(5, 0.1)
    assert {n: len(topics[n].sent) for n in PER_FRAME} == {n: 1 for n in PER_FRAME}
    odom = decode(topics[state.ODOM].sent[0], types().Odometry)
    assert odom.pose.pose.position.x > 0                      # the odometry went on meanwhile


def test_a_frame_the_odometry_made_nothing_of_publishes_no_pose() -> None:
    run = Frames()
    for name in PER_FRAME:
        run.topics[name].readers = 1
    run.feed.on_frame(frame(0), 0.0, 0, None)
    assert len(run.topics[state.ENCOUNTERS].sent) == 1
    assert not run.topics[state.ODOM].sent and not run.topics[state.TF].sent


def test_the_flags_go_out_on_a_change_whoever_reads() -> None:
    run = Frames()
    run(0, 0.0)
    run(1, 0.02)
    assert all(len(run.topics[name].sent) == 1 for name, _ in messages.FLAGS)   # latched
