"""``mctrl-tool decode``: a frame explained field by field, or a capture frame by frame."""
from __future__ import annotations

import argparse
from typing import Any, List, TextIO

from ..cli import ToolError
from ..explain import FrameError, explain, is_bad

HELP = "explain a frame field by field, or a capture"


def register(sub: Any, parameters: argparse.ArgumentParser) -> None:
    de = sub.add_parser("decode", help=HELP, description=HELP)
    de.add_argument("hex", nargs="*", help="the frame's bytes in hex, e.g. 66 AA 0B ...")
    de.add_argument("--capture", metavar="FILE",
                    help="print a capture frame by frame, flagging gaps, resyncs, bad checksums")
    de.set_defaults(fn=run)


def parse_hex(words: List[str]) -> bytes:
    text = "".join(words).replace(" ", "").replace(",", "").replace("0x", "")
    try:
        return bytes.fromhex(text)
    except ValueError:
        raise ToolError("not hex: {!r} (give bytes like 66 AA 0B ...)".format(" ".join(words))) \
            from None


def run(args: argparse.Namespace, out: TextIO) -> int:
    """Exit status 0 for a valid frame, 1 when its checksum or length byte is wrong."""
    if args.capture:
        return decode_capture_file(args.capture, out)
    if not args.hex:
        raise ToolError("decode needs a frame's bytes (decode 66 AA 0B ...) or --capture FILE")
    try:
        lines = explain(parse_hex(args.hex))
    except FrameError as err:
        raise ToolError(str(err)) from None
    for line in lines:
        print(line, file=out)
    return 1 if is_bad(lines) else 0


def decode_capture_file(path: str, out: TextIO) -> int:
    """A capture frame by frame; exit status 1 when it holds bad checksums or lengths."""
    from ...core.capture import CaptureError
    from ..capture import decode_capture
    try:
        _, bad = decode_capture(path, out)
    except CaptureError as err:
        raise ToolError(str(err)) from None
    return 1 if bad else 0
