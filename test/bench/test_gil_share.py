"""What holds the node's GIL: py-spy's raw samples, each counted for its thread and the
module of the innermost frame of this repository's code."""
from __future__ import annotations

from helpers import bench_module

gil_share = bench_module("gil_share")

OURS = "/tmp/clone/mctrl_node/"
THREADING = "Thread.run (/usr/lib/python3.11/threading.py:982)"
ROSPY = "/usr/lib/python3/dist-packages/rospy/impl/tcpros_base.py"


def sample(tid: int, thread: str, count: int, *frames: str) -> str:
    """One line of py-spy's raw format: the thread, its frames outermost first, a count."""
    return "thread ({}): {};{} {}".format(tid, thread, ";".join(frames), count)


RAW = "\n".join([
    sample(101, "mctrl-link-reader", 30, THREADING, "_run ({}core/link.py:300)".format(OURS),
           "_on_frame ({}common/node.py:215)".format(OURS),
           "update ({}core/odometry.py:108)".format(OURS)),
    sample(101, "mctrl-link-reader", 10, THREADING, "_run ({}core/link.py:300)".format(OURS),
           "publish ({}ros/publish.py:80)".format(OURS), "write_data ({}:700)".format(ROSPY)),
    sample(102, "/node/CtrlCmd", 5, "receive_loop ({}:800)".format(ROSPY),
           "deserialize (/tmp/ws/dgvmsg/msg/_DriverVelocity.py:120)"),
    sample(102, "/node/CtrlCmd", 15, "receive_loop ({}:800)".format(ROSPY),
           "on_ctrlcmd ({}common/node.py:140)".format(OURS)),
]) + "\n"


def test_each_sample_counts_for_its_thread_and_our_innermost_module(tmp_path) -> None:
    raw = tmp_path / "gil.raw"
    raw.write_text(RAW)
    got = gil_share.shares(str(raw), seconds=0.1)          # 100 sampling moments
    assert list(got) == ["mctrl-link-reader", "/node/CtrlCmd"]     # busiest first
    reader, cmd = got["mctrl-link-reader"], got["/node/CtrlCmd"]
    assert reader == {"all": 40.0, "mctrl_node.core.odometry": 30.0,
                      "mctrl_node.ros.publish": 10.0}       # rospy's send under ours
    assert cmd == {"all": 20.0, "mctrl_node.common.node": 15.0, "_DriverVelocity": 5.0}


def test_no_py_spy_is_said_not_raised(monkeypatch) -> None:
    monkeypatch.setattr(gil_share, "py_spy", lambda: None)
    assert gil_share.record(1, 1.0, "/nonexistent") == \
        "no py-spy (make bench installs it into .venv)"
