"""The figures of a commissioning report, each drawn from a run's JSON alone (``report``'s
``as_json``): the step responses, the UMBmark squares, the noise runs against the fitted
model, and the pose's predicted uncertainty along a run. No ROS, no I/O.

Each figure says how to read it in one sentence; the page (``html_report``) puts the
two together. A run without what a figure needs gets no such figure.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from ..core.covariance import ErrorModel
from . import noise
from .drawing import (
    CCW,
    CW,
    LEFT,
    MARK,
    MODEL,
    RIGHT,
    WIDE,
    Figure,
    labelled,
    legend_below,
    pyplot,
    svg_of,
)

Doc = Dict[str, Any]
#: The straight run and the turn in place the predicted uncertainty is drawn along.
GROWTH_DISTANCE = 5.0
GROWTH_TURN = 2.0 * math.pi
GROWTH_STEPS = 200
#: chi-square with two degrees of freedom at 95 %: the ellipse's squared radius.
CHI2_2_95 = 5.991464547107979
#: 1.96: a normal's 95 % half-width in standard deviations.
Z_95 = 1.959963984540054


def setting(doc: Doc, name: str) -> Any:
    """The value a run leaves ``name`` at: what it measured, else the setting."""
    return doc["params"].get(name, doc["settings"].get(name))


def step_response(doc: Doc, key: str) -> Optional[Figure]:
    """Commission's steps, a panel a side, with its deadband, top speed and 90 % time."""
    steps = doc["data"].get("step") or {}
    if not steps:
        return None
    plt = pyplot()
    sides = sorted(steps, key=lambda side: side != "left")
    fig, axes = plt.subplots(1, len(sides), figsize=WIDE, squeeze=False)
    m = doc["measured"]
    for n, (ax, side) in enumerate(zip(axes[0], sides)):
        step, colour = steps[side], LEFT if side == "left" else RIGHT
        ax.plot(step["t"], step["rpm"], ".-", color=colour, markersize=3, label="measured")
        ax.axhline(step["command_rpm"], color=MODEL, linestyle="--", linewidth=1,
                   label="command {:g} RPM".format(step["command_rpm"]))
        top = m.get("max_rpm", {}).get(side)
        if top is not None:
            ax.axhline(top, color=MODEL, linestyle=":", linewidth=1,
                       label="top speed {:g} RPM".format(top))
        dead = m.get("deadband_rpm", {}).get(side)
        if dead is not None:
            ax.axhspan(0, dead, color=MODEL, alpha=0.12, label="deadband {:g} RPM".format(dead))
        t90 = m.get("step_s", {}).get(side)
        if t90 is not None and t90 >= 0:
            ax.axvline(t90, color=MARK, linewidth=1.2, label="90 % at {:.3f} s".format(t90))
        labelled(ax, n, "{} side".format(side), "time from the command (s)", "motor speed (RPM)")
        high = max([top or 0.0, step["command_rpm"]] + list(step["rpm"]))
        ax.set_ylim(0, high * 1.1)
        legend_below(ax)
    title = "Step response per side"
    return Figure(key, title, "Each side driven alone from rest to the command: the dots "
                  "are its wheels' mean speed frame by frame, the green line the time it "
                  "reached 90 % of its steady speed; the grey band is the deadband (a "
                  "command below it does not turn the wheels from rest), the dotted line "
                  "the fastest the side went.", svg_of(fig, key, title))


def centroid(points: Sequence[Sequence[float]]) -> Tuple[float, float]:
    """The mean of (x, y) points."""
    return (sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points))


def umbmark_squares(doc: Doc, key: str) -> Optional[Figure]:
    """The squares' end errors before and after the correction, on one scale."""
    um = doc["data"].get("umbmark")
    if not um or not um["runs"]:
        return None
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=WIDE, sharex=True, sharey=True)
    for n, (ax, when, e_max) in enumerate(zip(axes, ("before", "after"),
                                              (um["e_max_before"], um["e_max_after"]))):
        for direction, colour, marker in (("cw", CW, "o"), ("ccw", CCW, "s")):
            pts = [r[when] for r in um["runs"] if r["direction"] == direction]
            if not pts:
                continue
            name = "clockwise" if direction == "cw" else "counter-clockwise"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, color=colour,
                    linestyle="none", label=name)
            cx, cy = centroid(pts)
            ax.plot([cx], [cy], "X", color=colour, markersize=11, markeredgecolor="black",
                    label="{} centroid".format(name))
        ax.plot([0], [0], "+", color="black", markersize=14, label="no error")
        labelled(ax, n, "{} the correction: E_max,syst {:.3f} m".format(when, e_max),
                 "x error, forward (m)", "y error, left (m)")
        ax.set_aspect("equal", adjustable="box")        # one scale, both panels
        legend_below(ax)
    title = "UMBmark: where the {:g} m squares ended".format(um["size"])
    return Figure(key, title, "Each point is where one square really ended less where the "
                  "odometry said it ended: on the left with the settings the squares were "
                  "driven with, on the right replayed with the corrected ones. The crosses "
                  "are each direction's centroid; E_max,syst is the larger centroid's "
                  "distance from zero, the systematic error Borenstein and Feng rank a "
                  "base by. A good correction brings both centroids to the black cross.",
                  svg_of(fig, key, title))


def ellipse(cov: Sequence[Sequence[float]], r2: float, n: int = 90
            ) -> Tuple[List[float], List[float]]:
    """The points of the ellipse x' cov^-1 x = r2."""
    a, b, d = cov[0][0], cov[0][1], cov[1][1]
    half = math.sqrt(max(((a - d) / 2.0) ** 2 + b * b, 0.0))
    l1, l2 = (a + d) / 2.0 + half, max((a + d) / 2.0 - half, 0.0)
    ang = 0.5 * math.atan2(2.0 * b, a - d)
    xs, ys = [], []
    for k in range(n + 1):
        t = 2.0 * math.pi * k / n
        u, v = math.sqrt(r2 * l1) * math.cos(t), math.sqrt(r2 * l2) * math.sin(t)
        xs.append(u * math.cos(ang) - v * math.sin(ang))
        ys.append(u * math.sin(ang) + v * math.cos(ang))
    return xs, ys


def inside(point: Sequence[float], cov: Sequence[Sequence[float]], r2: float) -> bool:
    """Whether ``point`` x' cov^-1 x <= r2 (inside the ellipse ``ellipse`` draws)."""
    a, b, d = cov[0][0], cov[0][1], cov[1][1]
    det = a * d - b * b
    x, y = point[0], point[1]
    return det > 0 and (d * x * x - 2.0 * b * x * y + a * y * y) / det <= r2


def mean_cov(runs: Sequence[Doc]) -> List[List[float]]:
    """The runs' model covariances averaged (they drive the same path)."""
    return [[sum(r["cov"][i][j] for r in runs) / len(runs) for j in (0, 1)] for i in (0, 1)]


def noise_runs(doc: Doc, key: str) -> Optional[Figure]:
    """The noise runs' errors against the fitted model's 95 % region, and the count."""
    nz = doc["data"].get("noise")
    if not nz or not nz["runs"]:
        return None
    plt = pyplot()
    fig, (ax, ax_turn) = plt.subplots(1, 2, figsize=WIDE)
    cov = mean_cov(nz["runs"])
    errors = [r["error"] for r in nz["runs"]]
    count = sum(inside(e, cov, CHI2_2_95) for e in errors)
    ax.plot([100.0 * e[0] for e in errors], [100.0 * e[1] for e in errors], "o", color=LEFT,
            label="runs: {} of {} inside".format(count, len(errors)))
    xs, ys = ellipse(cov, CHI2_2_95)
    ax.plot([100.0 * x for x in xs], [100.0 * y for y in ys], color=MODEL,
            label="the fitted model's 95 %")
    labelled(ax, 0, "out and back: end-point error", "x error, forward (cm)",
             "y error, left (cm)")
    ax.set_aspect("equal", adjustable="datalim")
    legend_below(ax)
    turns = nz["turns"]
    if turns:
        ns = list(range(1, len(turns) + 1))
        res = [math.degrees(t["residual"]) for t in turns]
        band = [math.degrees(Z_95 * math.sqrt(t["variance"])) for t in turns]
        ax_turn.fill_between(ns, [-b for b in band], band, color=MODEL, alpha=0.15,
                             label="the fitted model's 95 %")
        held = sum(abs(r) <= b for r, b in zip(res, band))
        ax_turn.plot(ns, res, "o", color=RIGHT, label="turns: {} of {} inside".format(
            held, len(res)))
        legend_below(ax_turn)
    labelled(ax_turn, 1, "turns in place: heading error", "turn (in order)",
             "heading error, systematic share out (deg)")
    title = "Noise runs against the fitted model"
    return Figure(key, title, "Each dot is one run's measured end less the odometry's. "
                  "If the fitted variances are right, about 95 % of the dots fall inside the "
                  "ellipse (left) and the band (right); many more outside means the "
                  "odometry's covariance is too small, all of them huddled at the centre "
                  "that it is too large. The turns' errors are drawn without the share of "
                  "the angle every turn erred by alike (a calibration left, not noise).",
                  svg_of(fig, key, title))


def straight(distance: float) -> List[Tuple[float, float]]:
    """The (left, right) steps of a straight run of ``distance`` m."""
    d = distance / GROWTH_STEPS
    return [(d, d)] * GROWTH_STEPS


def turn_in_place(angle: float, track: float) -> List[Tuple[float, float]]:
    """The (left, right) steps of a turn in place of ``angle`` rad on ``track``."""
    side = angle * track / 2.0 / GROWTH_STEPS
    return [(-side, side)] * GROWTH_STEPS


def uncertainty_growth(doc: Doc, key: str) -> Optional[Figure]:
    """One sigma of the pose the node's covariance gives along a run and a turn."""
    if doc["tool"] != "calibrate":
        return None
    plt = pyplot()
    travel, turn = setting(doc, "odom_travel_variance"), setting(doc, "odom_turn_variance")
    track = setting(doc, "wheel_separation") * setting(doc, "wheel_separation_multiplier")
    model = ErrorModel(travel, turn)
    fig, (ax, ax_turn) = plt.subplots(1, 2, figsize=WIDE)
    along = noise.growth(straight(GROWTH_DISTANCE), track, model)
    s = [GROWTH_DISTANCE * (k + 1) / GROWTH_STEPS for k in range(GROWTH_STEPS)]
    ax.plot(s, [100.0 * math.sqrt(c.xx) for c in along], color=LEFT, label="along (x)")
    ax.plot(s, [100.0 * math.sqrt(c.yy) for c in along], color=RIGHT, label="across (y)")
    labelled(ax, 0, "a {:g} m straight run".format(GROWTH_DISTANCE), "distance (m)",
             "standard deviation (cm)")
    legend_below(ax)
    spun = noise.growth(turn_in_place(GROWTH_TURN, track), track, model)
    a = [math.degrees(GROWTH_TURN) * (k + 1) / GROWTH_STEPS for k in range(GROWTH_STEPS)]
    ax_turn.plot(a, [math.degrees(math.sqrt(c.tt)) for c in spun], color=MARK,
                 label="heading")
    labelled(ax_turn, 1, "a turn in place", "angle turned (deg)", "standard deviation (deg)")
    legend_below(ax_turn)
    measured = "odom_travel_variance" in doc["params"]
    title = "The odometry's predicted uncertainty"
    return Figure(key, title, "How far off the pose may be, one standard deviation, as the "
                  "node's covariance grows from the {} variances (travel {:.3g} m^2/m, turn "
                  "{:.3g} rad^2/rad) on the calibrated track of {:.3f} m: along a straight "
                  "run the sideways error grows fastest (each heading error swings the rest "
                  "of the run), in a turn the heading's.".format(
                      "measured" if measured else "configured (not measured by this run)",
                      travel, turn, track), svg_of(fig, key, title))


#: The figures in the order a report shows them.
FIGURES: Sequence[Tuple[str, Callable[[Doc, str], Optional[Figure]]]] = (
    ("step", step_response), ("umbmark", umbmark_squares), ("noise", noise_runs),
    ("growth", uncertainty_growth))


def figures_of(doc: Doc, prefix: str) -> List[Figure]:
    """Every figure ``doc`` has the data for, keyed ``<prefix>-<figure>``."""
    out = []
    for name, draw in FIGURES:
        fig = draw(doc, "{}-{}".format(prefix, name))
        if fig is not None:
            out.append(fig)
    return out
