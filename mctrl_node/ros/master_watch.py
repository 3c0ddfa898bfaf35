"""Survive a roscore restart: register this node's topics and services again.

rospy registers once at start and never again, so after the master dies and a new one
comes up the node is invisible to it: new publishers never find our subscriptions.
This watch asks the master for its pid every 2 s and, when a different master
answers (or one answers again after an outage), repeats what rospy's RegManager does at
start. Existing connections (a publisher that stayed connected) keep working meanwhile.
"""
from __future__ import annotations

import threading
import xmlrpc.client
from typing import Any, Optional

import rosgraph
import rospy
from rospy.impl import registration

CHECK_PERIOD = 2.0


class MasterWatch:
    """Re-registers publications, subscriptions and services with a new master."""

    def __init__(self, period: float = CHECK_PERIOD) -> None:
        self.period = period
        self.master_up = True
        self._pid: Optional[int] = None
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    def start(self) -> None:
        self._pid = self._master_pid()
        self._thread = threading.Thread(target=self._run, name="mctrl-master-watch",
                                        daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(2.0)

    @staticmethod
    def _master() -> Any:
        return xmlrpc.client.ServerProxy(rosgraph.get_master_uri())

    def _master_pid(self) -> Optional[int]:
        try:
            code, _, pid = self._master().getPid(rospy.get_name())
        except (OSError, xmlrpc.client.Error):
            return None
        return int(pid) if code == 1 else None

    def _run(self) -> None:
        while not self._stop.wait(self.period) and not rospy.is_shutdown():
            pid = self._master_pid()
            if pid is None:
                if self.master_up:
                    rospy.logwarn("the ROS master is gone: driving on with the connections "
                                  "we have; waiting for a master to come back")
                self.master_up = False
                continue
            if pid != self._pid or not self.master_up:
                try:
                    self._register_all()
                except (OSError, xmlrpc.client.Error) as err:
                    rospy.logwarn_throttle(10.0, "re-registering with the master failed "
                                           "({}); retrying".format(err))
                    continue
                self._pid = pid
                rospy.loginfo("a ROS master is back: topics and services registered again")
            self.master_up = True

    def _register_all(self) -> None:
        master = self._master()
        caller = rospy.get_name()
        uri = rospy.core.get_node_uri()
        tm = registration.get_topic_manager()
        sm = registration.get_service_manager()
        for name, data_type in tm.get_publications():
            master.registerPublisher(caller, name, data_type, uri)
        for name, data_type in tm.get_subscriptions():
            code, _, publishers = master.registerSubscriber(caller, name, data_type, uri)
            if code == 1:   # connect to the publishers the new master knows, as rospy does
                for listener in registration.get_registration_listeners().listeners:
                    if isinstance(listener, registration.RegManager):
                        listener.publisher_update(name, publishers)
        for name, service_uri in sm.get_services():
            master.registerService(caller, name, service_uri, uri)
