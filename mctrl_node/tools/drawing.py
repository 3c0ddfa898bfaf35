"""The tools' one look for figures, and figures as SVG text to put inside a page.

matplotlib is imported here only (and only when a figure is drawn), so neither the node
nor a tool that draws nothing needs it. An SVG keeps its words as text (``svg.fonttype:
none``), so a reader can search, copy and zoom them; it carries no date and no random
ids, so the same data draws the same bytes; its ids are prefixed with the figure's key,
so several figures can stand in one page; and no string is read as mathtext (a ``$`` in
a path or a robot's name stays a ``$``).
"""
from __future__ import annotations

import io
import re
from html import escape
from typing import Any, Dict, NamedTuple

from .. import imports

INSTALL_MATPLOTLIB = "apt install python3-matplotlib (or pip install matplotlib)"
#: What a module that is there but fails as it loads raises: a binary mismatch comes as
#: either (numpy 2 beside a build for numpy 1 raises AttributeError).
LOAD_ERRORS = (ImportError, AttributeError)
#: One palette for every figure: the two sides, the two UMBmark directions, the model.
LEFT, RIGHT, MODEL, MARK = "#1f77b4", "#d62728", "#555555", "#2ca02c"
CW, CCW = "#1f77b4", "#ff7f0e"
STYLE: Dict[str, Any] = {
    "svg.fonttype": "none", "svg.hashsalt": "mctrl-tool", "text.parse_math": False,
    "text.usetex": False, "font.family": "DejaVu Sans", "font.size": 10,
    "axes.titlesize": 11, "axes.labelsize": 10, "legend.fontsize": 9,
    "axes.grid": True, "grid.alpha": 0.35, "axes.spines.top": False,
    "axes.spines.right": False, "figure.dpi": 100, "savefig.dpi": 100,
    "lines.linewidth": 1.6, "figure.autolayout": False,
}
#: A row of panels, inches (their legends below them).
WIDE = (9.0, 4.6)


class DrawingError(Exception):
    """matplotlib cannot be used here: the message says what to install or fix."""


class Figure(NamedTuple):
    """One figure of a page: its key (an id in the page), its title, the sentence that
    says how to read it, and its SVG text."""

    key: str
    title: str
    reading: str
    svg: str


def pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, in the tools' style."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except LOAD_ERRORS as err:
        raise DrawingError(imports.explain(err, "matplotlib", INSTALL_MATPLOTLIB)) from err
    style = {k: v for k, v in STYLE.items() if k in matplotlib.rcParams}
    matplotlib.rcParams.update(style)
    return plt


def labelled(ax: Any, n: int, title: str, xlabel: str, ylabel: str) -> None:
    """A panel's title and axis labels, each with an id (``ax<n>-title``, ``-xlabel``,
    ``-ylabel``) the page's checks find it by."""
    ax.set_title(title).set_gid("ax{}-title".format(n))
    ax.set_xlabel(xlabel).set_gid("ax{}-xlabel".format(n))
    ax.set_ylabel(ylabel).set_gid("ax{}-ylabel".format(n))


def legend_below(ax: Any) -> None:
    """The panel's legend under its x label, where it hides no data."""
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)


def finished(fig: Any, title: str) -> None:
    """The figure's title (id ``title``) and its panels laid out."""
    fig.suptitle(title, fontsize=12, fontweight="bold").set_gid("title")
    fig.tight_layout()


def svg_text(fig: Any, key: str, title: str) -> str:
    """A finished figure as an ``<svg>`` element for a page: its ids prefixed with
    ``key``, its title as the SVG's ``<title>``."""
    out = io.StringIO()
    fig.savefig(out, format="svg", metadata={"Date": None})
    return inline_svg(out.getvalue(), key, title)


def svg_of(fig: Any, key: str, title: str) -> str:
    """The figure finished, as ``svg_text``, and closed."""
    finished(fig, title)
    text = svg_text(fig, key, title)
    pyplot().close(fig)
    return text


def inline_svg(text: str, key: str, title: str) -> str:
    """A matplotlib SVG file made an element of a page (see ``svg_text``); it stays a
    file of its own too (docs/commissioning.md shows them so). The page's style fits
    its width to the page's."""
    text = text[text.index("<svg"):]
    ids = set(re.findall(r'\bid="([^"]+)"', text))

    def prefixed(m: "re.Match[str]") -> str:
        name = m.group(2)
        return m.group(1) + (key + "-" + name if name in ids else name) + m.group(3)
    text = re.sub(r'(\bid="|href="#|url\(#)([^")]+)([")])', prefixed, text)
    head = text.index(">")
    label = ' role="img" aria-labelledby="{k}-svgtitle">\n <title id="{k}-svgtitle">{t}</title>'
    return text[:head] + label.format(k=key, t=escape(title)) + text[head + 1:]
