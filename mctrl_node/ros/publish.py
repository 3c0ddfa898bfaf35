"""Per-frame topics, published from the reader's own thread and never blocking it.

rospy's ``queue_size`` gives every subscriber connection a thread of its own, and every
``publish()`` hands the message to it: a thread switch and two GIL transfers per topic
per frame, most of the node's CPU (docs/performance.md, "Measured choices"). A
DirectPublisher serializes and writes in the caller's thread instead. Plain ``queue_size=None``
publishing would block the caller on a subscriber that stops reading (a paused
``rostopic echo | less``), so one ``poll`` first asks every subscriber's socket whether
it can take more: a subscriber that cannot misses the message, as a full rospy queue
would have dropped it, and the others get it at once.
"""
from __future__ import annotations

import select
import warnings
from typing import Any, Dict, List, Optional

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
        self._sockets = SocketCheck()
        self.missed = 0

    @property
    def name(self) -> str:
        return self._pub.resolved_name

    def get_num_connections(self) -> int:
        return self._pub.get_num_connections()

    def listened(self) -> bool:
        """Whether any subscriber is connected: asked every frame, so without rospy's
        lock (it replaces the list of connections, never changes one in place)."""
        return bool(self._impl.connections)

    def publish(self, msg: Any) -> None:
        """Send ``msg`` to every subscriber that can take it now. Raises
        rospy.ROSException once the topic is closed (as rospy's publish does)."""
        impl = self._impl
        conns = impl.connections
        if not conns:
            return
        full = self._sockets.full(conns)
        impl.acquire()
        try:
            if not full:
                impl.publish(msg)
                return
            self.missed += len(full)
            for c in conns:
                if not any(c is f for f in full):
                    impl.publish(msg, connection_override=c)
        finally:
            impl.release()

    def unregister(self) -> None:
        self._pub.unregister()


class SocketCheck:
    """Which of a topic's connections cannot take more data now: one ``poll``, no wait.

    rospy replaces a topic's list of connections whenever one comes or goes (it never
    changes a list in place), so the poll set is rebuilt only for a new list.
    A connection without a socket to ask, or one whose peer hung up, is not counted
    full: rospy's own write finds out what became of it and drops it.
    """

    def __init__(self) -> None:
        self._conns: Optional[List[Any]] = None
        self._by_fd: Dict[int, Any] = {}
        self._poller = select.poll()

    def full(self, conns: List[Any]) -> List[Any]:
        if conns is not self._conns:
            self._watch(conns)
        if not self._by_fd:
            return []
        ready = [fd for fd, events in self._poller.poll(0) if events & WRITE_OR_ERROR]
        if len(ready) == len(self._by_fd):
            return []
        return [c for fd, c in self._by_fd.items() if fd not in ready]

    def _watch(self, conns: List[Any]) -> None:
        self._conns = conns
        self._by_fd = {}
        self._poller = select.poll()
        for c in conns:
            sock = getattr(c, "socket", None)
            try:
                fd = sock.fileno() if sock is not None else -1
            except OSError:
                fd = -1
            if fd >= 0:
                self._by_fd[fd] = c
                self._poller.register(fd, select.POLLOUT)
