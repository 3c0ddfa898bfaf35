"""The parser fuzzer, briefly (``make soak`` runs it for 10^6 inputs)."""
from __future__ import annotations

import os
import subprocess
import sys

import fuzz_parser
from hypothesis import given, settings
from hypothesis import strategies as st

HERE = os.path.dirname(os.path.abspath(__file__))


@settings(max_examples=2000, deadline=None)
@given(st.one_of(st.binary(max_size=2048), st.sampled_from(fuzz_parser.seeds())))
def test_fuzz_properties_hold(data: bytes) -> None:
    fuzz_parser.check(data)


def test_the_seeds_find_frames() -> None:
    assert [fuzz_parser.check(s) for s in fuzz_parser.seeds()] == [1, 3, 1, 1, 1]


def test_fuzzer_runs_and_finds_nothing() -> None:
    out = subprocess.run([sys.executable, os.path.join(HERE, "fuzz_parser.py"), "--runs",
                          "3000"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    text = out.stdout + out.stderr
    assert "Done 3000 runs" in text or "hypothesis ran 3000 inputs" in text
