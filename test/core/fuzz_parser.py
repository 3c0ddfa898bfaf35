#!/usr/bin/env python3
"""Fuzz the feedback parser: any bytes, any chunking.

    test/core/fuzz_parser.py --runs 1000000      # atheris (coverage-guided) if installed,
                                             # else hypothesis with the same budget

Checks for every input: ``feed`` raises nothing (no exception is documented), every
frame it yields has an accepted length byte and fields inside their wire ranges, it
re-encodes to a frame that decodes the same, the buffer stays under one frame, and the
counters add up (bytes in = frames x 52 + skipped + buffered).
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import sys
from typing import List

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from mctrl_node.core import protocol as p  # noqa: E402

RANGES = {
    "lf_encoder": (0, 2 ** 32 - 1), "rf_encoder": (0, 2 ** 32 - 1),
    "lb_encoder": (0, 2 ** 32 - 1), "rb_encoder": (0, 2 ** 32 - 1),
    "soc": (0, 255), "voltage_raw": (0, 65535), "current_raw": (-32768, 32767),
    "cycles": (0, 65535), "obstacle": (0, 255), "comm1": (0, 255), "comm2": (0, 255),
    "temperature": (-128, 127), "humidity": (0, 255),
}


def check(data: bytes) -> int:
    """Run one input; the first byte picks the chunk size. Returns the frames found."""
    if not data:
        return 0
    step = data[0] + 1
    body = data[1:]
    parser = p.FeedbackParser()
    found: List[p.Feedback] = []
    for i in range(0, len(body), step):
        found += parser.feed(body[i:i + step])
        assert parser.buffered < p.FEEDBACK_LEN, parser.buffered
    for fb in found:
        assert fb.length_byte in p.FEEDBACK_LENGTH_BYTES, fb
        for name, (lo, hi) in RANGES.items():
            value = getattr(fb, name)
            assert lo <= value <= hi, (name, value)
        assert p.decode_feedback(p.encode_feedback(fb)) == fb
    st = parser.stats
    assert st.bytes_in == len(body)
    assert st.bytes_in == st.frames * p.FEEDBACK_LEN + st.bytes_skipped + parser.buffered
    assert st.frames == len(found)
    return len(found)


def seeds() -> List[bytes]:
    """Inputs that reach the interesting paths at once: valid, broken, nested frames."""
    good = p.encode_feedback(p.make_feedback((1, 2, 3, 4), comm1=0x1F))
    bad = bytearray(good)
    bad[-1] ^= 1
    return [b"\x00" + good, b"\x05" + good * 3, b"\x33" + bytes(bad[:20]) + good,
            b"\x01" + b"\x88\xBB\x31" + good, b"\xff" + b"\x88" * 60 + good]


def run_atheris(runs: int) -> None:
    import atheris
    corpus = os.path.join(os.path.dirname(os.path.abspath(__file__)), ".fuzz-corpus")
    os.makedirs(corpus, exist_ok=True)
    for i, s in enumerate(seeds()):
        with open(os.path.join(corpus, "seed{}".format(i)), "wb") as f:
            f.write(s)

    def one(data: bytes) -> None:
        check(data)

    atheris.instrument_func(p._FrameParser.feed)   # coverage guidance inside the parser
    atheris.instrument_func(check)
    atheris.Setup([sys.argv[0], "-runs={}".format(runs), "-max_len=4096",
                   "-print_final_stats=1", corpus], one)
    atheris.Fuzz()


def run_hypothesis(runs: int) -> None:
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    @settings(max_examples=runs, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.one_of(st.binary(max_size=4096), st.sampled_from(seeds())))
    def prop(data: bytes) -> None:
        check(data)
    prop()
    print("fuzz_parser: hypothesis ran {} inputs, no failure".format(runs))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100000)
    ap.add_argument("--engine", choices=("auto", "atheris", "hypothesis"), default="auto")
    args = ap.parse_args()
    engine = args.engine
    if engine == "auto":
        engine = "atheris" if importlib.util.find_spec("atheris") else "hypothesis"
    print("fuzz_parser: {} inputs with {}".format(args.runs, engine), flush=True)
    for s in seeds():
        check(s)
    if engine == "atheris":
        run_atheris(args.runs)
    else:
        run_hypothesis(args.runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
