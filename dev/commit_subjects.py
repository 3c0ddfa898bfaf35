#!/usr/bin/env python3
"""The commit subject rule (docs/development.md, "Commits"), for ``make lint``.

``PREFIX[, PREFIX]: what the commit does``, in the imperative, 72 characters at most.
``commit_subjects.py REV`` checks every commit after REV; prints each subject that
breaks the rule with why, and exits 1 if there is one.
"""
from __future__ import annotations

import re
import subprocess
import sys
from typing import List

#: One per room of the house (docs/development.md, "The tree"), and the rest of the repo.
PREFIXES = ("core", "common", "ros", "ros2", "sim", "tools", "msgs", "config", "launch",
            "bench", "test", "docs", "build", "ci")
MAX_LENGTH = 72
SUBJECT = re.compile(r"^(?P<prefixes>[a-z0-9]+(?:, [a-z0-9]+)*): (?P<rest>\S.*)$")


def problems(subject: str) -> List[str]:
    """What is wrong with one subject; empty when nothing is."""
    out = []
    if len(subject) > MAX_LENGTH:
        out.append("over {} characters".format(MAX_LENGTH))
    m = SUBJECT.match(subject)
    if m is None:
        return out + ["not 'prefix: what it does'"]
    unknown = [p for p in m.group("prefixes").split(", ") if p not in PREFIXES]
    if unknown:
        out.append("unknown prefix {} (one of {})".format(", ".join(unknown),
                                                         ", ".join(PREFIXES)))
    verb = m.group("rest").split()[0]
    third_person = verb.endswith("s") and not verb.endswith(("ss", "us", "is"))
    if not verb[0].islower():
        out.append("starts with {!r}: a lower-case verb says what it does".format(verb))
    elif verb.endswith(("ed", "ing")) or third_person:
        out.append("{!r} is not the imperative ('add', not 'adds' or 'added')".format(verb))
    return out


def main(argv: List[str]) -> int:
    log = subprocess.run(["git", "log", "--format=%s", argv[1] + "..HEAD"], check=True,
                         capture_output=True, text=True).stdout
    bad = [(s, problems(s)) for s in log.splitlines() if problems(s)]
    for subject, why in bad:
        print("{}\n    {}".format(subject, "; ".join(why)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
