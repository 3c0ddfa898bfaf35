"""DirectPublisher: publishes from the caller's thread and is never stalled by a
subscriber that stops reading."""
from __future__ import annotations

import threading
from typing import List

from helpers import wait_until
from mctrl_node.ros.publish import DirectPublisher
from ros_messages import StalledSubscriber

PAYLOAD = 16 * 1024
# How much a loopback socket takes before it is full depends on the kernel's buffer
# tuning (~2 MB here): the flood goes on until the stalled one has missed AFTER_FULL
# messages, up to 64 MB.
MESSAGES_MAX = 4000
AFTER_FULL = 50


def test_a_stalled_subscriber_misses_messages_and_the_others_get_them(roscore,
                                                                      rosclient) -> None:
    from std_msgs.msg import String
    pub = DirectPublisher("/direct_publisher_test", String)
    got: List[str] = []
    live = rosclient.Subscriber("/direct_publisher_test", String,
                                lambda m: got.append(m.data[:8]), queue_size=AFTER_FULL)
    stalled = None
    try:
        assert wait_until(lambda: pub.get_num_connections() == 1, 10.0)
        assert pub.listened()
        stalled = StalledSubscriber(roscore.uri, pub.name, String)
        assert wait_until(lambda: pub.get_num_connections() == 2, 10.0)
        done = threading.Event()
        sent: List[str] = []

        def flood() -> None:
            for i in range(MESSAGES_MAX):
                sent.append("{:08d}".format(i))
                pub.publish(String(data=sent[-1] + "x" * PAYLOAD))
                # in step with the live subscriber: its socket never has a backlog
                if not wait_until(lambda: len(got) > i, 5.0):
                    return
                if pub.missed >= AFTER_FULL:
                    break
            done.set()

        threading.Thread(target=flood, daemon=True).start()
        assert done.wait(120.0), "publish() blocked, or the live subscriber missed some"
        assert pub.missed >= AFTER_FULL, pub.missed     # the stalled socket did fill
        assert got == sent                               # and the live one missed none
    finally:
        if stalled is not None:
            stalled.close()
        live.unregister()
        pub.unregister()


def test_listened_follows_the_subscribers_and_the_close(roscore, rosclient) -> None:
    from std_msgs.msg import String
    pub = DirectPublisher("/direct_publisher_listened", String)
    try:
        assert not pub.listened()
        sub = rosclient.Subscriber("/direct_publisher_listened", String, lambda m: None)
        assert wait_until(pub.listened, 10.0)
        sub.unregister()
        assert wait_until(lambda: not pub.listened(), 10.0)
    finally:
        pub.unregister()
    assert not pub.listened()          # closed: rospy's list of connections is gone
