"""``mctrl-tool plot``: one PNG of a recorded run: the odom path, wheel speeds, battery.

Reads the bag with rosbags (pip install rosbags, Python >= 3.10) or, where that is not
importable (Noetic's Python 3.8), with ROS's own rosbag module; draws with matplotlib.
All are imported only here, so the node never needs them.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Tuple

from .. import imports

# How each optional module is installed, said when it is missing.
INSTALL_ROSBAGS = "pip install rosbags (Python >= 3.10), or apt install python3-rosbag"
INSTALL_MATPLOTLIB = "apt install python3-matplotlib (or pip install matplotlib)"
# What a module that is there but fails as it loads raises: a binary mismatch comes as
# either (numpy 2 beside a build for numpy 1 raises AttributeError).
LOAD_ERRORS = (ImportError, AttributeError)


class PlotError(Exception):
    """The bag cannot be plotted; the message says why."""


Messages = Dict[str, List[Tuple[float, Any]]]   # a message of either generation


def load_with_rosbags(path: str, topics: Tuple[str, ...]) -> Messages:
    """The bag's messages on ``topics`` through rosbags (pip, Python >= 3.10)."""
    from pathlib import Path

    from rosbags.highlevel import AnyReader, AnyReaderError
    from rosbags.rosbag1 import ReaderError
    from rosbags.typesys import Stores, get_typestore
    out: Messages = {t: [] for t in topics}
    try:
        with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS1_NOETIC)) as r:
            conns = [c for c in r.connections if c.topic in out]
            # an empty list would mean "every connection" to rosbags
            for conn, t, raw in (r.messages(connections=conns) if conns else ()):
                out[conn.topic].append((t * 1e-9, r.deserialize(raw, conn.msgtype)))
    except (OSError, ValueError, AnyReaderError, ReaderError) as err:
        raise PlotError("cannot read {}: {}".format(path, err)) from err
    return out


def load_with_rosbag(path: str, topics: Tuple[str, ...]) -> Messages:
    """The same through ROS's own rosbag module (python3-rosbag; Noetic's Python 3.8)."""
    import rosbag
    out: Messages = {t: [] for t in topics}
    try:
        with rosbag.Bag(path) as bag:
            for topic, msg, t in bag.read_messages(topics=list(topics)):
                out[topic].append((t.to_sec(), msg))
    except (OSError, ValueError, rosbag.ROSBagException) as err:
        raise PlotError("cannot read {}: {}".format(path, err)) from err
    return out


def _load(path: str, topics: Tuple[str, ...]) -> Messages:
    """rosbags where it imports, else ROS's rosbag."""
    try:
        import rosbags.highlevel  # noqa: F401
    except LOAD_ERRORS as err:
        if not imports.is_missing(err):
            raise PlotError("plot: " + imports.explain(err, "rosbags", INSTALL_ROSBAGS)) from err
        try:
            import rosbag  # noqa: F401
        except LOAD_ERRORS as err2:
            if not imports.is_missing(err2):
                raise PlotError("plot: " + imports.explain(err2, "rosbag", INSTALL_ROSBAGS)) \
                    from err2
            raise PlotError("plot reads bags with rosbags or ROS's rosbag module, and "
                            "neither is installed: " + INSTALL_ROSBAGS) from None
        return load_with_rosbag(path, topics)
    return load_with_rosbags(path, topics)


def plot_bag(path: str, output: str, *, odom: str = "/odom", joints: str = "/joint_states",
             battery: str = "/battery") -> str:
    """Draw the bag at ``path`` into ``output``; returns a one-line summary."""
    data = _load(path, (odom, joints, battery))
    if not any(data.values()):
        raise PlotError("{} has none of {}, {}, {}: record them with rosbag record".format(
            path, odom, joints, battery))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except LOAD_ERRORS as err:
        raise PlotError("plot: " + imports.explain(err, "matplotlib", INSTALL_MATPLOTLIB)) \
            from err

    t0 = min(v[0][0] for v in data.values() if v)
    fig, (ax_path, ax_wheel, ax_bat) = plt.subplots(3, 1, figsize=(8, 12),
                                                    gridspec_kw={"height_ratios": [2, 1, 1]})
    fig.suptitle("MCtrlNode run: {}".format(path.rsplit("/", 1)[-1]))

    xs = [m.pose.pose.position.x for _, m in data[odom]]
    ys = [m.pose.pose.position.y for _, m in data[odom]]
    length = sum(math.hypot(x1 - x0, y1 - y0) for x0, y0, x1, y1 in zip(xs, ys, xs[1:], ys[1:]))
    if xs:
        ax_path.plot(xs, ys, "-", color="tab:blue", label="odom")
        ax_path.plot(xs[0], ys[0], "o", color="tab:green", label="start")
        ax_path.plot(xs[-1], ys[-1], "s", color="tab:red", label="end")
        ax_path.legend(loc="best")
    ax_path.set_title("path from {} ({:.2f} m)".format(odom, length))
    ax_path.set_xlabel("x (m)")
    ax_path.set_ylabel("y (m)")
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.grid(True)

    if data[joints]:
        names = list(data[joints][0][1].name)
        ts = [t - t0 for t, _ in data[joints]]
        for i, name in enumerate(names):
            ax_wheel.plot(ts, [m.velocity[i] if len(m.velocity) > i else float("nan")
                               for _, m in data[joints]], label=name)
        ax_wheel.legend(loc="best", fontsize="small")
    ax_wheel.set_title("wheel speeds from " + joints)
    ax_wheel.set_xlabel("time (s)")
    ax_wheel.set_ylabel("rad/s")
    ax_wheel.grid(True)

    if data[battery]:
        ts = [t - t0 for t, _ in data[battery]]
        ax_bat.plot(ts, [m.voltage for _, m in data[battery]], color="tab:orange", label="V")
        ax_soc = ax_bat.twinx()
        ax_soc.plot(ts, [m.percentage * 100.0 for _, m in data[battery]], color="tab:green",
                    label="SOC")
        ax_soc.set_ylabel("SOC (%)", color="tab:green")
        ax_soc.set_ylim(0, 105)
    ax_bat.set_title("battery from " + battery)
    ax_bat.set_xlabel("time (s)")
    ax_bat.set_ylabel("voltage (V)", color="tab:orange")
    ax_bat.grid(True)

    fig.tight_layout()
    fig.savefig(output, dpi=80)
    plt.close(fig)
    return "{} odom, {} joint_states, {} battery messages; path {:.2f} m".format(
        len(data[odom]), len(data[joints]), len(data[battery]), length)
