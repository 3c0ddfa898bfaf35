"""The diagnostics thread on its own: it publishes, wakes when poked, and stops."""
from __future__ import annotations

import threading
from typing import List

from helpers import wait_until
from mctrl_node.common.schedule import Schedule
from mctrl_node.common.status import Tasks
from mctrl_node.core.command import Drive
from mctrl_node.core.link import SerialLink
from mctrl_node.core.odometry import Odometry
from mctrl_node.core.settings import make_settings


def test_the_diagnostics_thread_publishes_and_stops(rosclient, tmp_path) -> None:
    from diagnostic_msgs.msg import DiagnosticArray

    from mctrl_node.ros.diagnostics import Diagnostics
    s = make_settings({}, {"port": str(tmp_path / "no-such-port")})
    link = SerialLink(s.port, on_frame=lambda fb, t: None)      # never started: not open
    drive = Drive()
    got: List[str] = []
    lock = threading.Lock()

    def on_diag(m) -> None:
        with lock:
            got.extend(st.message for st in m.status if st.name.endswith(": serial link"))
    sub = rosclient.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=20)
    tasks = Tasks(s, link, drive, Odometry(drive.geometry), lambda: None, lambda: 0)
    schedule = Schedule(tasks, 1.0, s.feedback_timeout, Diagnostics(tasks).publish)
    try:
        schedule.start()
        assert wait_until(lambda: any("not open" in m for m in got), 10.0)
        n = len(got)
        schedule.poke()                             # a wake with nothing changed
        assert wait_until(lambda: len(got) > n, 5.0)   # and it publishes on
    finally:
        schedule.stop()
        sub.unregister()
    thread = schedule._thread
    assert thread is not None and not thread.is_alive()
    assert schedule.level == 2
