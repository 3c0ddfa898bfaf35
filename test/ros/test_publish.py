"""DirectPublisher: publishes from the caller's thread and is never stalled by a
subscriber that stops reading."""
from __future__ import annotations

import threading
import time
from typing import List

from helpers import StalledSubscriber, wait_until
from mctrl_node.ros.publish import DirectPublisher

PAYLOAD = 16 * 1024
MESSAGES = 400      # 6.4 MB: far beyond what the stalled connection's buffers hold


def test_a_stalled_subscriber_misses_messages_and_the_others_get_them(roscore,
                                                                      rosclient) -> None:
    from std_msgs.msg import String
    pub = DirectPublisher("/direct_publisher_test", String)
    got: List[str] = []
    live = rosclient.Subscriber("/direct_publisher_test", String,
                                lambda m: got.append(m.data[:8]), queue_size=MESSAGES)
    stalled = None
    try:
        assert wait_until(lambda: pub.get_num_connections() == 1, 10.0)
        stalled = StalledSubscriber(roscore.uri, pub.name, String)
        assert wait_until(lambda: pub.get_num_connections() == 2, 10.0)
        done = threading.Event()

        def flood() -> None:
            for i in range(MESSAGES):
                pub.publish(String(data="{:08d}".format(i) + "x" * PAYLOAD))
                # in step with the live subscriber: its socket never has a backlog
                if not wait_until(lambda: len(got) > i, 5.0):
                    return
            done.set()

        threading.Thread(target=flood, daemon=True).start()
        assert done.wait(60.0), "publish() blocked, or the live subscriber missed some"
        assert pub.missed > 0                      # the stalled socket did fill
        assert got == ["{:08d}".format(i) for i in range(MESSAGES)]   # it missed none
    finally:
        if stalled is not None:
            stalled.close()
        live.unregister()
        pub.unregister()
