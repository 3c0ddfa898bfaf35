"""``mctrl-tool plot``: one PNG of a recorded run: the odom path, wheel speeds, battery.

Reads the bag with rosbags (pip install rosbags, Python >= 3.10) or, where that is not
importable (Noetic's Python 3.8), with ROS's own rosbag module; draws with matplotlib in
the tools' look (``drawing``), and with ``--html`` also a self-contained page of the same
figure as SVG. All are imported only here, so the node never needs them.
"""
from __future__ import annotations

import math
import os
from html import escape
from typing import Any, Dict, List, Optional, Tuple

from .. import imports
from ..version import VERSION
from . import drawing
from .atomic import write_beside
from .drawing import LOAD_ERRORS

# How each optional module is installed, said when it is missing.
INSTALL_ROSBAGS = "pip install rosbags (Python >= 3.10), or apt install python3-rosbag"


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
             battery: str = "/battery", html: Optional[str] = None) -> str:
    """Draw the bag at ``path`` into ``output`` (and, with ``html``, that page); returns a
    one-line summary."""
    data = _load(path, (odom, joints, battery))
    if not any(data.values()):
        raise PlotError("{} has none of {}, {}, {}: record them with rosbag record".format(
            path, odom, joints, battery))
    try:
        plt = drawing.pyplot()
    except drawing.DrawingError as err:
        raise PlotError("plot: {}".format(err)) from err
    t0 = min(v[0][0] for v in data.values() if v)
    fig, (ax_path, ax_wheel, ax_bat) = plt.subplots(3, 1, figsize=(8, 12),
                                                    gridspec_kw={"height_ratios": [2, 1, 1]})
    length = draw_path(ax_path, data[odom], odom)
    draw_wheels(ax_wheel, data[joints], joints, t0)
    draw_battery(ax_bat, data[battery], battery, t0)
    title = "MCtrlNode run: {}".format(os.path.basename(path))
    drawing.finished(fig, title)
    summary = "{} odom, {} joint_states, {} battery messages; path {:.2f} m".format(
        len(data[odom]), len(data[joints]), len(data[battery]), length)
    try:
        fig.savefig(output, dpi=80)
        if html is not None:
            write_page(html, path, summary, drawing.Figure(
                "run", title, READING, drawing.svg_text(fig, "run", title)))
    finally:
        plt.close(fig)
    return summary


READING = ("The path is the odometry's, from the green start to the red end, with equal "
           "scales on both axes; the wheel speeds are the joint states' (rad/s, each "
           "wheel a line), the battery its voltage and its state of charge.")


def draw_path(ax: Any, odom: List[Tuple[float, Any]], topic: str) -> float:
    """The odometry's path; its length, m."""
    xs = [m.pose.pose.position.x for _, m in odom]
    ys = [m.pose.pose.position.y for _, m in odom]
    length = sum(math.hypot(x1 - x0, y1 - y0) for x0, y0, x1, y1 in zip(xs, ys, xs[1:], ys[1:]))
    if xs:
        ax.plot(xs, ys, "-", color=drawing.LEFT, label="odom")
        ax.plot(xs[0], ys[0], "o", color=drawing.MARK, label="start")
        ax.plot(xs[-1], ys[-1], "s", color=drawing.RIGHT, label="end")
        ax.legend(loc="best")
    drawing.labelled(ax, 0, "path from {} ({:.2f} m)".format(topic, length), "x (m)", "y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    return length


def draw_wheels(ax: Any, joints: List[Tuple[float, Any]], topic: str, t0: float) -> None:
    if joints:
        names = list(joints[0][1].name)
        ts = [t - t0 for t, _ in joints]
        for i, name in enumerate(names):
            ax.plot(ts, [m.velocity[i] if len(m.velocity) > i else float("nan")
                         for _, m in joints], label=name)
        ax.legend(loc="best", fontsize="small")
    drawing.labelled(ax, 1, "wheel speeds from " + topic, "time (s)", "wheel speed (rad/s)")


def draw_battery(ax: Any, battery: List[Tuple[float, Any]], topic: str, t0: float) -> None:
    if battery:
        ts = [t - t0 for t, _ in battery]
        ax.plot(ts, [m.voltage for _, m in battery], color=drawing.CCW, label="V")
        ax_soc = ax.twinx()
        ax_soc.plot(ts, [m.percentage * 100.0 for _, m in battery], color=drawing.MARK,
                    label="SOC")
        ax_soc.set_ylabel("SOC (%)", color=drawing.MARK)
        ax_soc.set_ylim(0, 105)
    drawing.labelled(ax, 2, "battery from " + topic, "time (s)", "voltage (V)")
    ax.yaxis.label.set_color(drawing.CCW)


def write_page(html: str, bag: str, summary: str, figure: drawing.Figure) -> None:
    """The run's page: what was read, and the figure."""
    from .html_report import document, figure_html  # its figures need scipy; plot's not
    intro = "Recorded run {} ({}), drawn by mctrl-tool {}.".format(
        escape(bag), escape(summary), escape(VERSION))
    write_beside(html, document("MCtrlNode run: {}".format(os.path.basename(bag)), intro,
                                figure_html(figure)))
