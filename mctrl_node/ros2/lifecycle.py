"""The managed (lifecycle) ROS 2 node, ``-p managed:=true``: the same ``Driver`` as the
unmanaged node, made on configure and released on cleanup.

What each state means for the chassis (docs/ros2.md "Managed node"): unconfigured, the
port is closed; inactive, the port is open, the keepalive sends braked stop frames and
commands are not obeyed, while feedback, odometry and diagnostics are published; active,
commands are obeyed as the unmanaged node obeys them. Cleanup, shutdown, an error in a
transition and every signal end with the stop frame and the port released. A lasting
internal fault (``core.faults``) of an active or inactive node goes through ``on_error``:
the transition out of that state fails, then the stop frame, the port released,
unconfigured; a configure makes a new driver.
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
ERROR = TransitionCallbackReturn.ERROR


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
        self.active = False
        self._ended = False
        # A lasting fault's transition runs on the executor's thread, as the lifecycle
        # services' do (rclpy's state machine has no lock of its own).
        self._fault_wake = node.create_guard_condition(self._fail_for_fault)

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            if self._ended:
                return FAILURE
            try:
                self.driver = self._make()
                self.driver.core.fault_end.on_fatal = lambda line: self._fault_wake.trigger()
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
            if self.driver is None or self.driver.fault:
                return FAILURE
            self.driver.set_active(True)
            self.active = True
            self._log.info("active: commands are obeyed")
            return SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            self.active = False
            if self.driver is not None:
                self.driver.set_active(False)
                if self.driver.fault:
                    return ERROR           # on to on_error: released, unconfigured
            self._log.info("inactive: stop frames, the motors braked; commands not obeyed")
            return SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        with self._lock:
            if self.driver is not None and self.driver.fault:
                return ERROR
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

    def _fail_for_fault(self) -> None:
        """A lasting internal fault (the executor's thread): the transition out of the
        state the node is in, failed on purpose, so that on_error releases the driver."""
        with self._lock:
            driver, active = self.driver, self.active
        if driver is None or not driver.fault:
            return
        self._log.error("internal fault: {}: leaving {} through on_error".format(
            driver.fault, "active" if active else "inactive"))
        if active:
            self._node.trigger_deactivate()
        else:
            self._node.trigger_cleanup()

    def end(self) -> None:
        """Shutting down, or a signal: the stop frame last, nothing configures again."""
        with self._lock:
            self._ended = True
            self._release()

    def _release(self) -> None:
        """The stop frame, the port closed, and what the driver made destroyed."""
        driver, self.driver = self.driver, None
        self.active = False
        if driver is not None:
            driver.shutdown("released")
            driver.destroy_handles()
