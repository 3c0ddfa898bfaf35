"""The commissioning report: made by the seeded emulator runs (``conftest``), opened in a
real browser (Debian's Chromium, headless), rebuilt from the JSON alone, and refused
for a file that is not such a run, with nothing written half."""
from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, List

import pytest

import browser
from helpers import LONG_ROS_FREE, ROOT
from mctrl_node.core.settings import make_settings
from mctrl_node.tools.params_file import show
from mctrl_node.tools.report import Report
from seeded import HOSTILE, NODE, Made

#: The seeded runs drive the emulated chassis in real time, and the browser is the
#: ROS 1 set-up's: the ROS 1 legs run these.
ROS1_LEGS = pytest.mark.skipif(os.environ.get("ROS_VERSION") == "2",
                            reason="ROS-free and run by the ROS 1 legs")
NO_BROWSER = browser.missing()
BROWSER = pytest.mark.skipif(NO_BROWSER is not None, reason=NO_BROWSER or "")
#: Each figure a commission and a calibrate report hold: its words a reader finds.
FIGURES = {
    "run1-step": ["Step response per side", "left side", "right side",
                  "time from the command (s)", "motor speed (RPM)"],
    "run2-umbmark": ["UMBmark: where the 0.5 m squares ended", "x error, forward (m)",
                     "y error, left (m)", "clockwise centroid"],
    "run2-noise": ["Noise runs against the fitted model", "x error, forward (cm)",
                   "the fitted model's 95 %"],
    "run2-growth": ["The odometry's predicted uncertainty", "distance (m)",
                    "standard deviation (cm)", "angle turned (deg)"],
}


def tool(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "mctrl-tool")] +
                          list(args), capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def both(seeded_commission: Made, seeded_calibrate: Made, tmp_path_factory) -> Path:
    """The report of both seeded runs, made from their JSON."""
    out = tmp_path_factory.mktemp("report") / "robot.html"
    res = tool("report", str(seeded_commission.folder / "run.json"),
               str(seeded_calibrate.folder / "run.json"), "-o", str(out))
    assert res.returncode == 0, res.stderr
    return out


def figure_words(page: browser.Page, key: str) -> Dict[str, Any]:
    """Of figure ``key``: every word of its SVG, its title's, and per panel (an axes
    group) whether it has its title and both axis labels."""
    return page.evaluate("""(() => {
      const svg = document.querySelector('figure#%s svg');
      if (!svg) return null;
      const said = sel => Array.from(svg.querySelectorAll(sel)).map(e => e.textContent);
      const panels = Array.from(svg.querySelectorAll('g[id*="-axes_"]')).map(g =>
        ['title', 'xlabel', 'ylabel'].every(w => g.querySelector('g[id$="-' + w + '"] text')));
      return {words: said('text').join(' '), title: said('g[id="%s-title"] text'),
              panels: panels, caption: document.querySelector('figure#%s figcaption')
              .textContent};
    })()""" % (key, key, key))


def not_blank(png: bytes) -> float:
    """The share of the screenshot's pixels that are not the page's white."""
    from PIL import Image
    image = Image.open(io.BytesIO(png)).convert("L")
    pixels = list(image.getdata())
    return sum(p < 240 for p in pixels) / len(pixels)


@ROS1_LEGS
@LONG_ROS_FREE
@BROWSER
def test_the_report_opens_in_a_real_browser_with_every_figure(both: Path, seeded_commission,
                                                              seeded_calibrate) -> None:
    with browser.Chromium() as chromium:
        page = chromium.open(str(both))
        for key, words in FIGURES.items():
            got = figure_words(page, key)
            assert got is not None, "no figure " + key
            assert got["title"] and got["title"][0] == words[0], got["title"]
            assert got["panels"] and all(got["panels"]), (key, got["panels"])
            for word in words:
                assert word in got["words"], (key, word)
            assert len(got["caption"]) > 100
        for n, made in enumerate((seeded_commission, seeded_calibrate), 1):
            cells = page.evaluate("""Array.from(document.querySelectorAll(
                'section#run%d table.values tr')).slice(1).map(
                r => Array.from(r.cells).map(c => c.textContent))""" % n)
            shown = {row[0]: row[1] for row in cells}
            assert made.json()["params"] and len(shown) == len(made.json()["params"])
            for name, value in made.json()["params"].items():
                assert shown.get(name) == show(value), (name, shown.get(name))
        assert page.evaluate("document.querySelectorAll('ul.problems li').length") == 0
        assert page.requests == [page.url], page.requests      # the page itself, nothing else
        assert not page.console and not page.errors, (page.console, page.errors)
        assert not_blank(page.screenshot()) > 0.05


@ROS1_LEGS
@LONG_ROS_FREE
@BROWSER
def test_markup_from_files_the_robot_and_the_command_line_comes_out_as_text(
        both: Path) -> None:
    """A settings file in a folder named with a script and quotes, its comment, the port
    and --node holding the same: each is text on the page, and no script is there."""
    html = both.read_text()
    assert "<script" not in html.lower()
    with browser.Chromium() as chromium:
        page = chromium.open(str(both))
        text = page.evaluate("document.body.textContent")
        assert page.evaluate("document.scripts.length") == 0
        assert "sticker " + HOSTILE in text                 # the YAML comment
        assert NODE in text and "conf" + HOSTILE.replace("/", "|") in text   # node, folders
        assert page.evaluate("document.title") == "Commissioning report: " + NODE
        assert not page.console and not page.errors, (page.console, page.errors)


@ROS1_LEGS
@pytest.mark.parametrize("which", ["seeded_commission", "seeded_calibrate"])
def test_a_report_rebuilt_from_the_json_alone_equals_the_one_written_at_the_robot(
        which: str, request, tmp_path) -> None:
    made: Made = request.getfixturevalue(which)
    assert made.code in (0, 1), made.transcript
    again = tmp_path / "again.html"
    res = tool("report", str(made.folder / "run.json"), "-o", str(again))
    assert res.returncode == 0, res.stderr
    assert again.read_bytes() == (made.folder / "report.html").read_bytes()
    assert "report written to" in made.transcript


def small_run(tool_name: str = "calibrate", node: str = "/MCtrlNode") -> Dict[str, Any]:
    """A run's JSON as the tool writes it, without driving: one value measured."""
    report = Report(tool_name, make_settings({}, {}))
    report.found("gear_ratio", 17.5)
    report.meta.update(date="2026-12-24T12:00:00+00:00", node=node, port="/dev/ttyUSB0")
    return report.as_json()


def refused(tmp_path: Path, docs: List[Any], *raw: str) -> subprocess.CompletedProcess:
    """``mctrl-tool report`` of these files over a target that exists: it must stay."""
    paths = []
    for n, doc in enumerate(docs):
        path = tmp_path / "run{}.json".format(n)
        path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
        paths.append(str(path))
    target = tmp_path / "report.html"
    target.write_text("the old report\n")
    res = tool("report", *paths, *raw, "-o", str(target))
    assert res.returncode == 2, (res.stdout, res.stderr)
    assert target.read_text() == "the old report\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [Path(p).name for p in paths] + ["report.html"])          # no half file beside it
    assert "Traceback" not in res.stderr and "no report written" in res.stderr
    return res


@pytest.mark.parametrize("change, said", [
    ({"format_version": 2}, "format version 2, and this mctrl-tool reads version 1: make "
     "the report with the newer mctrl-tool"),
    ({"format_version": "1"}, 'format version "1"'),
    ({"format": None}, "written by an mctrl-tool calibrate older than format versions"),
    ({"format": "something else", "tool": "x"}, "not a file of mctrl-tool commission or "
     "calibrate"),
    ({"params": [1, 2]}, "damaged: params"),
    ({"tool": "drive"}, "damaged: tool"),
    ({"data": {"umbmark": {"runs": [{"direction": "cw"}], "size": 1}}}, "damaged data"),
])
def test_a_file_not_of_this_format_is_refused_and_nothing_is_written(tmp_path, change,
                                                                    said: str) -> None:
    doc = small_run()
    doc.update(change)
    doc = {k: v for k, v in doc.items() if v is not None}
    assert said in refused(tmp_path, [doc]).stderr


def test_text_that_is_not_json_and_runs_of_two_robots_are_refused(tmp_path) -> None:
    assert "not a JSON file" in refused(tmp_path, ["{ nope"]).stderr
    assert "not a file of mctrl-tool" in refused(tmp_path, [[1, 2, 3]]).stderr
    two = refused(tmp_path, [small_run(node="/robot1/MCtrlNode"),
                             small_run("commission", node="/robot2/MCtrlNode")]).stderr
    assert "2 robots (/robot1/MCtrlNode, /robot2/MCtrlNode): make one report each" in two


def test_a_report_is_renamed_over_its_target_whole(tmp_path) -> None:
    run = tmp_path / "run.json"
    run.write_text(json.dumps(small_run()))
    target = tmp_path / "report.html"
    target.write_text("old")
    os.chmod(str(target), 0o640)
    res = tool("report", str(run), "-o", str(target))
    assert res.returncode == 0, res.stderr
    text = target.read_text()
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert "17.5" in text and oct(os.stat(str(target)).st_mode & 0o777) == "0o640"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html", "run.json"]


@ROS1_LEGS
@BROWSER
def test_the_browser_check_sees_a_request_and_a_console_error(tmp_path) -> None:
    """The checks above can fail: a page that loads an image from the network and
    logs an error is seen doing both."""
    page_file = tmp_path / "bad.html"
    page_file.write_text('<!DOCTYPE html><html><body><img src="http://127.0.0.1:9/x.png">'
                         '<script>console.error("broken")</script></body></html>')
    with browser.Chromium() as chromium:
        page = chromium.open(str(page_file))
    assert "http://127.0.0.1:9/x.png" in page.requests
    assert any("broken" in line for line in page.console), page.console


SVG = "{http://www.w3.org/2000/svg}"


def words(svg: str) -> List[str]:
    """A figure's title, its panels' titles and axis labels, in order."""
    import xml.etree.ElementTree as ET
    out = []
    for g in ET.fromstring(svg).iter(SVG + "g"):
        if g.get("id", "").endswith(("-title", "-xlabel", "-ylabel")):
            out += [t.text or "" for t in g.iter(SVG + "text")]
    return out


def test_the_docs_figures_are_what_their_runs_json_draws() -> None:
    """docs/commissioning.md shows docs/report/'s figures (make report-figures): each is
    what the committed runs draw with this code, and each is shown."""
    from mctrl_node.tools.run_figures import figures_of
    folder = os.path.join(ROOT, "docs", "report")
    doc_text = open(os.path.join(ROOT, "docs", "commissioning.md"), encoding="utf-8").read()
    drawn = []
    for n, name in enumerate(("commission", "calibrate"), 1):
        with open(os.path.join(folder, name + ".json")) as f:
            for fig in figures_of(json.load(f), "run{}".format(n)):
                file_name = fig.key.split("-", 1)[1] + ".svg"
                with open(os.path.join(folder, file_name), encoding="utf-8") as f:
                    committed = f.read()
                assert words(committed) == words(fig.svg) and words(fig.svg), file_name
                assert "](report/{})".format(file_name) in doc_text, file_name
                drawn.append(file_name)
    assert sorted(drawn) == sorted(n for n in os.listdir(folder) if n.endswith(".svg"))
    assert len(drawn) == 4
