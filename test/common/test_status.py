"""The diagnostic statuses both nodes publish, without ROS."""
from __future__ import annotations

from mctrl_node.common.status import ERROR, NAMES, OK, WARN, Status, Tasks
from mctrl_node.core import protocol as p
from mctrl_node.core.command import Drive
from mctrl_node.core.link import SerialLink
from mctrl_node.core.odometry import Odometry
from mctrl_node.core.settings import make_settings


def tasks(tmp_path, feedback=None) -> Tasks:
    s = make_settings({}, {"port": str(tmp_path / "no-port")})
    drive = Drive()
    return Tasks(s, SerialLink(s.port, on_frame=lambda fb, t: None), drive,
                 Odometry(drive.geometry), lambda: feedback, lambda: 3)


def test_merge_summary_is_diagnostic_updaters() -> None:
    st = Status("x")
    st.summary(OK, "fine")
    st.merge_summary(WARN, "slow")             # a worse kind replaces the message
    assert (st.level, st.message) == (WARN, "slow")
    st.merge_summary(ERROR, "down")            # the same kind (not OK) is appended
    assert (st.level, st.message) == (ERROR, "slow; down")
    st.merge_summary(OK, "ignored")            # a better one changes nothing
    assert (st.level, st.message) == (ERROR, "slow; down")


def test_every_status_without_feedback_and_with_the_port_closed(tmp_path) -> None:
    out = {st.name: st for st in tasks(tmp_path).all()}
    assert list(out) == list(NAMES)
    assert out["serial link"].level == ERROR and "not open" in out["serial link"].message
    for name in ("motor drivers", "BMS and sensors", "battery", "RC override", "bumpers"):
        assert (out[name].level, out[name].message) == (WARN, "no feedback yet"), name
    link = dict(out["serial link"].values)
    assert link["messages missed by subscribers not reading"] == "3"
    assert out["commands"].level == OK and dict(out["commands"].values)["source"] == "none"


def test_levels_follow_the_feedback(tmp_path) -> None:
    fb = p.make_feedback((0, 0, 0, 0), soc=10, comm1=0b0001)
    out = {st.name: st for st in tasks(tmp_path, fb).all()}
    assert out["motor drivers"].level == ERROR and "LF" in out["motor drivers"].message
    assert out["battery"].level == ERROR and "10 %" in out["battery"].message
    fb = p.make_feedback((0, 0, 0, 0), soc=25)
    out = {st.name: st for st in tasks(tmp_path, fb).all()}
    assert out["battery"].level == WARN and out["motor drivers"].level == OK
