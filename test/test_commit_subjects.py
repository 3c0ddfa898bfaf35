"""The commit subject rule ``make lint`` holds (dev/commit_subjects.py)."""
from __future__ import annotations

import os
import sys

from helpers import ROOT

sys.path.insert(0, os.path.join(ROOT, "dev"))
import commit_subjects  # noqa: E402


def test_a_subject_is_a_known_prefix_and_an_imperative() -> None:
    for good in ("core: stop both sides when one stalls", "ros, ros2: publish motion_state",
                 "docs: pass the house tree through a test", "bench: focus on the reader"):
        assert commit_subjects.problems(good) == [], good
    for bad, why in (("Review: tidy", "prefix"), ("tests: add one", "unknown prefix"),
                     ("core: stops both sides", "imperative"),
                     ("core: added a stall rule", "imperative"),
                     ("core: Stall rule", "lower-case verb"), ("tidy the tree", "prefix:"),
                     ("docs: " + "a" * 70, "over 72")):
        assert any(why in p for p in commit_subjects.problems(bad)), bad


def test_the_rule_is_documented_with_the_same_prefixes() -> None:
    text = open(os.path.join(ROOT, "docs", "development.md"), encoding="utf-8").read()
    section = text.split("## Commits", 1)[1].split("\n## ", 1)[0]
    for prefix in commit_subjects.PREFIXES:
        assert "`{}`".format(prefix) in section, prefix
