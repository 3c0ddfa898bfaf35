"""The managed (lifecycle) ROS 2 node, ``-p managed:=true``: the same ``Driver`` as the
unmanaged node, made on configure and released on cleanup.

What each state means for the chassis (docs/ros2.md "Managed node"): unconfigured, the
port is closed; inactive, the port is open, the keepalive sends braked stop frames and
commands are not obeyed, while feedback, odometry and diagnostics are published; active,
commands are obeyed as the unmanaged node obeys them. Cleanup, shutdown, an error in a
transition and every signal end with the stop frame and the port released.
"""
from __future__ import annotations

import threading
from typing import Callable, Optional

from rclpy.lifecycle import LifecycleState, ManagedEntity, TransitionCallbackReturn
from rclpy.node import Node

from ..common.startup import Refused, begin
from .node import Driver

SUCCESS = TransitionCallbackReturn.SUCCESS
FAILURE = TransitionCallbackReturn.FAILURE


class ManagedDriver(ManagedEntity):
    """The lifecycle node's managed entity: it owns the ``Driver`` from configure to
    cleanup. Transitions run on the executor's thread and ``end`` on the
    main thread's signal: one lock keeps them apart."""

    def __init__(self, node: Node, make: Callable[[], Driver]) -> None:
        self._node = node
        self._log = node.get_logger()
        self._make = make
        self._lock = threading.Lock()
        self.driver: Optional[Driver] = None
        self._ended = False

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            if self._ended:
                return FAILURE
            try:
                self.driver = self._make()
                self.driver.set_active(False)
                begin(self.driver)
            except Refused as err:
                self._log.error("configure failed: " + err.text)
                self._release()
                return FAILURE
            except Exception as err:     # rclpy goes on to on_error, saying nothing
                self._log.error("configure: {}: {}".format(type(err).__name__, err))
                raise
            self._log.info("inactive: the port is open, the motors braked; commands are "
                           "obeyed once activated")
            return SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            if self.driver is None:
                return FAILURE
            self.driver.set_active(True)
            self._log.info("active: commands are obeyed")
            return SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            if self.driver is not None:
                self.driver.set_active(False)
            self._log.info("inactive: stop frames, the motors braked; commands not obeyed")
            return SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            self._release()
            self._log.info("unconfigured: the port is released")
            return SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.end()
        return SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            self._log.error("a transition from {} failed: the motors are stopped and the "
                            "port closed (unconfigured)".format(state.label))
            self._release()
            return SUCCESS

    def end(self) -> None:
        """Shutting down, or a signal: the stop frame last, nothing configures again."""
        with self._lock:
            self._ended = True
            self._release()

    def _release(self) -> None:
        """The stop frame, the port closed, and what the driver made destroyed."""
        driver, self.driver = self.driver, None
        if driver is not None:
            driver.shutdown("released")
            driver.destroy_handles()
