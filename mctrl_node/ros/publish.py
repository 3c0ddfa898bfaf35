"""Per-frame topics, published from the reader's own thread and never blocking it.

rospy's ``queue_size`` gives every subscriber connection a thread of its own, and every
``publish()`` hands the message to it: a thread switch and two GIL transfers per topic
per frame, which at 50..221 frames/s were most of the node's CPU. A DirectPublisher
serializes and writes in the caller's thread instead. Plain ``queue_size=None``
publishing would block the caller on a subscriber that stops reading (a paused
``rostopic echo | less``), so one ``poll`` first asks every subscriber's socket whether
it can take more: a subscriber that cannot misses the message, as a full rospy queue
would have dropped it, and the others get it at once.
"""
from __future__ import annotations

import select
import warnings
from typing import Any, Dict, List

import rospy

WRITE_OR_ERROR = select.POLLOUT | select.POLLERR | select.POLLHUP | select.POLLNVAL


class DirectPublisher:
    """A rospy publisher whose ``publish()`` writes from the calling thread, skipping
    subscribers whose sockets are full; ``missed`` counts the messages they lost."""

    def __init__(self, name: str, data_class: type) -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SyntaxWarning)   # no queue_size is the point
            self._pub = rospy.Publisher(name, data_class, queue_size=None)
        self._impl = self._pub.impl
        self.missed = 0

    @property
    def name(self) -> str:
        return self._pub.resolved_name

    def get_num_connections(self) -> int:
        return self._pub.get_num_connections()

    def publish(self, msg: Any) -> None:
        """Send ``msg`` to every subscriber that can take it now; raises what rospy's
        publish raises (rospy.ROSException once the topic is closed)."""
        conns = list(self._impl.connections)
        if not conns:
            return
        full = full_connections(conns)
        if not full:
            self._pub.publish(msg)
            return
        self.missed += len(full)
        skip = {id(c) for c in full}
        impl = self._impl
        impl.acquire()
        try:
            for c in conns:
                if id(c) not in skip:
                    impl.publish(msg, connection_override=c)
        finally:
            impl.release()

    def unregister(self) -> None:
        self._pub.unregister()


def full_connections(conns: List[Any]) -> List[Any]:
    """The connections whose socket cannot take more data now (one ``poll``, no wait).

    A connection without a socket to ask, or one whose peer hung up, is not counted
    full: rospy's own write finds out what became of it and drops it.
    """
    by_fd: Dict[int, Any] = {}
    for c in conns:
        sock = getattr(c, "socket", None)
        try:
            fd = sock.fileno() if sock is not None else -1
        except OSError:
            fd = -1
        if fd >= 0:
            by_fd[fd] = c
    if not by_fd:
        return []
    poller = select.poll()
    for fd in by_fd:
        poller.register(fd, select.POLLOUT)
    ready = {fd for fd, events in poller.poll(0) if events & WRITE_OR_ERROR}
    return [c for fd, c in by_fd.items() if fd not in ready]
