"""The report's "how exact" column and docs/commissioning.md's table say the same words."""
from __future__ import annotations

import os
import re
from typing import Dict

from helpers import ROOT
from mctrl_node.tools import accuracy


def docs_table() -> Dict[str, str]:
    """docs/commissioning.md's "how exact" table: the first column (no backticks) ->
    the third."""
    text = open(os.path.join(ROOT, "docs", "commissioning.md"), encoding="utf-8").read()
    table = text.split("## What each number means, and how exact it is", 1)[1]
    rows = [line for line in table.split("\n\n", 2)[1].splitlines() if line.startswith("|")]
    out = {}
    for line in rows[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        out[re.sub(r"`", "", cells[0])] = cells[2]
    return out


def test_the_reports_words_are_the_docs_table() -> None:
    assert docs_table() == accuracy.HOW_EXACT


def test_each_name_finds_its_row_by_the_tool_that_measured_it() -> None:
    assert accuracy.how_exact("gear_ratio", "commission") == "as the counts"
    assert accuracy.how_exact("gear_ratio", "calibrate") == "within 0.5 %"
    assert accuracy.how_exact("right_wheel_radius_multiplier", "calibrate") == \
        "ratio within 0.3 %"
    assert accuracy.how_exact("noise_runs", "calibrate") is None
    assert accuracy.unit("mm_per_count") == "mm" and accuracy.unit("feedback_hz") == "Hz"
