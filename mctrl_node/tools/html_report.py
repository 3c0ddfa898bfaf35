"""A commissioning report: one self-contained HTML file of one robot's runs (``commission``
and ``calibrate``, from their JSON alone), to open from a USB stick or an e-mail.

No ROS, no network, no script: the figures are inline SVG whose words are text, the
style is in the page, and the page's own policy forbids it to load anything. Every
string from a file, the robot or a command line is escaped. The page is made whole
before a byte is written, then written beside its target and renamed over it.
"""
from __future__ import annotations

from html import escape
from typing import Any, Dict, List, Optional, Sequence

from ..version import VERSION
from . import accuracy
from .atomic import write_beside
from .drawing import Figure
from .params_file import show
from .report import INTERVAL, differs, interval_text
from .run_figures import figures_of

Doc = Dict[str, Any]
#: Nothing but the page's own style and inline images: no request leaves the file.
POLICY = "default-src 'none'; style-src 'unsafe-inline'; img-src data:"
STYLE = """
body { font: 15px/1.45 "DejaVu Sans", Verdana, sans-serif; color: #222; margin: 2em auto;
       max-width: 62em; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { margin-top: 2em; border-bottom: 2px solid #ccc; }
table { border-collapse: collapse; margin: 0.8em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.differs td { background: #fff4d6; } .note { color: #666; font-size: 0.9em; }
ul.problems li { color: #a40000; } dl.meta { display: grid; grid-template-columns: max-content auto;
  gap: 0.1em 1em; } dl.meta dt { font-weight: bold; } dl.meta dd { margin: 0; }
figure { margin: 1.5em 0; } figure svg { max-width: 100%; height: auto; }
figcaption { margin-top: 0.4em; } code { font-size: 0.95em; }
@media print { h2 { break-before: page; } figure { break-inside: avoid; } }
"""


class ReportError(Exception):
    """The runs cannot make one report (two robots): the message says what to do."""


def text(value: Any) -> str:
    """A value as the table says it, escaped."""
    if isinstance(value, dict):
        return escape(", ".join("{} {}".format(k, show(v)) for k, v in value.items()))
    return escape(show(value))


def interval(pair: Optional[Sequence[Optional[float]]]) -> str:
    """A measured 95 % interval, escaped; "" if none."""
    return escape(interval_text(*pair)) if pair else ""


def values_table(doc: Doc) -> str:
    """Each parameter the run measured beside its setting, unit, exactness, interval."""
    rows = []
    for name, value in doc["params"].items():
        note = doc["notes"].get(name)
        setting = text(doc["settings"].get(name, "")) + (
            ' <span class="note"># {}</span>'.format(escape(note)) if note else "")
        rows.append('<tr{}><td><code>{}</code></td><td class="num">{}</td><td>{}</td>'
                    '<td>{}</td><td>{}</td><td>{}</td></tr>'.format(
                        ' class="differs"' if differs(doc["differences"], name) else "",
                        escape(name),
                        text(value), setting, escape(accuracy.unit(name)),
                        escape(accuracy.how_exact(name, doc["tool"]) or ""),
                        interval(doc["measured"].get(name + INTERVAL))))
    if not rows:
        return "<p>This run measured no parameter.</p>"
    return ('<table class="values"><thead><tr><th>parameter</th><th>measured</th>'
            '<th>set now</th><th>unit</th><th>how exact</th><th>95 % interval</th></tr>'
            '</thead><tbody>\n{}\n</tbody></table>'.format("\n".join(rows)))


def measured_table(doc: Doc) -> str:
    """What the run measured that is no parameter: figures about the chassis."""
    rows = ['<tr><td><code>{}</code></td><td class="num">{}</td><td>{}</td><td>{}</td></tr>'
            .format(escape(name), text(value), escape(accuracy.unit(name)),
                    escape(accuracy.how_exact(name, doc["tool"]) or ""))
            for name, value in doc["measured"].items() if not name.endswith(INTERVAL)]
    if not rows:
        return ""
    return ('<table class="measured"><thead><tr><th>measured</th><th>value</th><th>unit</th>'
            '<th>how exact</th></tr></thead><tbody>\n{}\n</tbody></table>'.format(
                "\n".join(rows)))


def findings(doc: Doc) -> str:
    """The verdict, then each problem and difference in a sentence."""
    problems, diffs = doc["problems"], doc["differences"]
    if not problems and not diffs:
        return '<p class="verdict">Everything measured agrees with the current settings.</p>'
    out = ['<p class="verdict">{} difference(s) from the settings, {} problem(s).</p>'.format(
        len(diffs), len(problems))]
    if problems:
        out.append('<ul class="problems">{}</ul>'.format(
            "".join("<li>{}</li>".format(escape(str(p))) for p in problems)))
    if diffs:
        out.append('<ul class="differences">{}</ul>'.format(
            "".join("<li>{}</li>".format(escape(str(d))) for d in diffs)))
    return "\n".join(out)


META = (("date", "date"), ("mctrl-tool", "version"), ("port", "port"),
        ("settings file", "settings_file"), ("node", "node"), ("command", "command"))


def meta_list(doc: Doc) -> str:
    """When and how the run was made, as a definition list."""
    meta = doc["meta"]
    items = []
    for label, key in META:
        value = meta.get(key)
        if isinstance(value, list):
            value = " ".join(str(v) for v in value)
        items.append("<dt>{}</dt><dd>{}</dd>".format(
            escape(label), escape(str(value)) if value not in (None, "") else "none"))
    return '<dl class="meta">{}</dl>'.format("".join(items))


def figure_html(fig: Figure) -> str:
    """A figure with its caption: its title and how to read it."""
    return '<figure id="{}">\n{}<figcaption><strong>{}.</strong> {}</figcaption></figure>'.format(
        fig.key, fig.svg, escape(fig.title), escape(fig.reading))


def run_section(doc: Doc, n: int) -> str:
    """Run ``n``'s section: how it was made, findings, values, figures."""
    key = "run{}".format(n)
    title = "{} {}: {}".format(n, doc["tool"], doc["meta"].get("date", ""))
    parts = ['<section id="{}"><h2>{}</h2>'.format(key, escape(title)), meta_list(doc),
             findings(doc), "<h3>Values</h3>", values_table(doc), measured_table(doc)]
    parts += [figure_html(f) for f in figures_of(doc, key)]
    return "\n".join(parts + ["</section>"])


def drawn(doc: Doc, n: int, name: str) -> str:
    """``run_section`` of a run read from a file; ReportError if its data is damaged
    (the format checks its shape, not every sample's)."""
    try:
        return run_section(doc, n)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as err:
        raise ReportError("{}: damaged data ({}: {})".format(
            name, type(err).__name__, err)) from err


def robot_of(docs: Sequence[Doc]) -> str:
    """The one robot the runs are of (their ``--node``); ReportError if two."""
    nodes = sorted({str(d["meta"].get("node", "")) for d in docs})
    if len(nodes) > 1:
        raise ReportError("these runs are of {} robots ({}): make one report each".format(
            len(nodes), ", ".join(nodes)))
    return nodes[0]


def document(title: str, intro: str, body: str) -> str:
    """A whole self-contained page: ``intro`` and ``body`` are HTML already escaped."""
    return """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="{policy}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>{style}</style>
</head>
<body>
<header><h1>{title}</h1>
<p>{intro}</p></header>
{body}
</body>
</html>
""".format(policy=POLICY, title=escape(title), style=STYLE, intro=intro, body=body)


def page(docs: Sequence[Doc], names: Optional[Sequence[str]] = None) -> str:
    """The whole report of ``docs`` (runs of one robot, in the order given; ``names``:
    their files, for the error of one whose data cannot be drawn)."""
    robot = robot_of(docs)
    dates = [str(d["meta"].get("date", "")) for d in docs]
    intro = ("{} run{}: {}, {} to {}. Made by mctrl-tool {}; each figure says how to read "
             "it, and docs/commissioning.md what each number means.".format(
                 len(docs), "" if len(docs) == 1 else "s",
                 escape(", ".join(d["tool"] for d in docs)), escape(min(dates)),
                 escape(max(dates)), escape(VERSION)))
    body = "\n".join(drawn(doc, n, names[n - 1] if names else "run {}".format(n))
                     for n, doc in enumerate(docs, 1))
    return document("Commissioning report: {}".format(robot), intro, body)


def write_report(path: str, docs: List[Doc], names: Optional[Sequence[str]] = None) -> None:
    """The report of ``docs`` made whole, then written beside ``path`` and renamed."""
    write_beside(path, page(docs, names))
