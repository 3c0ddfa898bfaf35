"""``mctrl-tool capture`` and ``mctrl-tool decode --capture`` (no ROS).

``capture`` records what the controller sends (the tool itself sends nothing, so the
chassis is not commanded); the node's ``~capture`` records both ways while it drives.
``decode --capture`` prints a capture frame by frame and flags what a technician looks
for: gaps in either direction, bytes skipped to resync, bad checksums and length bytes.
"""
from __future__ import annotations

import statistics
from typing import Dict, List, Optional, Sequence, TextIO, Tuple

from ..core import chassis
from ..core import protocol as p
from ..core.capture import FROM_CONTROLLER, TO_CONTROLLER, Chunk, load_capture
from .explain import STATES

#: Longest interval between control frames the manual allows, s (it asks for 50..200 ms).
MAX_COMMAND_INTERVAL = 0.2
#: A feedback interval this many times the capture's median is a gap.
FEEDBACK_GAP_FACTOR = 3.0



def command_text(c: p.Command) -> str:
    return "control   L {:+5d} R {:+5d}  {} / {}  bumper sensors {}{}".format(
        c.left_rpm, c.right_rpm, STATES[c.left_state], STATES[c.right_state],
        "F" if c.front_bumper_enabled else "-", "R" if c.rear_bumper_enabled else "-")


def feedback_text(fb: p.Feedback, head: str = "feedback  ") -> str:
    """One line of every field a person watches (the capture's and monitor's)."""
    lost = fb.lost_wheels
    return (head + "enc {} | bat {}% {:.1f}V {:+.2f}A | bump {}{} | rc {} | lost {} | "
            "{}C {}%").format(" ".join(str(e) for e in fb.encoders), fb.soc, fb.voltage,
                              fb.current, "F" if fb.front_bumper else "-",
                              "R" if fb.rear_bumper else "-", "ON" if fb.rc_active else "off",
                              " ".join(lost) or "none", fb.temperature, fb.humidity)


class DirectionDecoder:
    """One direction of a capture: its parser, its last frame time, its gap rule."""

    def __init__(self, direction: str, gap: float) -> None:
        self.direction = direction
        self.parser = (p.FeedbackParser() if direction == FROM_CONTROLLER
                       else p.CommandParser())
        self.gap = gap
        self.last: Optional[float] = None
        self.flags: Dict[str, int] = {"gaps": 0, "resyncs": 0, "bad checksums": 0,
                                      "bad length bytes": 0}

    def lines(self, chunk: Chunk) -> List[str]:
        st = self.parser.stats
        before = (st.bytes_skipped, st.checksum_errors, st.length_errors)
        frames = self.parser.feed(chunk.data)
        out: List[str] = []
        skipped = st.bytes_skipped - before[0]
        for name, count in (("bad checksums", st.checksum_errors - before[1]),
                            ("bad length bytes", st.length_errors - before[2])):
            if count:
                self.flags[name] += count
                out.append("{} candidate(s) with a {}".format(count, name[:-1].upper()))
        if skipped:
            self.flags["resyncs"] += 1
            out.append("RESYNC: {} byte(s) skipped".format(skipped))
        if frames and self.last is not None and chunk.time - self.last > self.gap:
            self.flags["gaps"] += 1
            out.append("GAP: {:.0f} ms without a frame in this direction{}".format(
                (chunk.time - self.last) * 1000, self._gap_note(chunk.time - self.last)))
        if frames:
            self.last = chunk.time
        for f in frames:
            out.append(command_text(f) if isinstance(f, p.Command) else feedback_text(f))
        return out

    def _gap_note(self, seconds: float) -> str:
        if self.direction == TO_CONTROLLER and seconds > chassis.CONTROLLER_WATCHDOG:
            return " (over the controller's {:.0f} ms watchdog: it stopped the chassis)".format(
                chassis.CONTROLLER_WATCHDOG * 1000)
        return ""


def feedback_gap(chunks: Sequence[Chunk]) -> float:
    times = [c.time for c in chunks if c.direction == FROM_CONTROLLER]
    steps = [b - a for a, b in zip(times, times[1:]) if b > a]
    return FEEDBACK_GAP_FACTOR * statistics.median(steps) if steps else float("inf")


def decode_capture(path: str, out: TextIO) -> Tuple[int, int]:
    """Print the capture at ``path``; returns (frames, bad candidates)."""
    chunks = load_capture(path)
    decoders = {FROM_CONTROLLER: DirectionDecoder(FROM_CONTROLLER, feedback_gap(chunks)),
                TO_CONTROLLER: DirectionDecoder(TO_CONTROLLER, MAX_COMMAND_INTERVAL)}
    print("{}: {} chunks ({} = controller -> host, {} = host -> controller)".format(
        path, len(chunks), FROM_CONTROLLER, TO_CONTROLLER), file=out)
    for chunk in chunks:
        for line in decoders[chunk.direction].lines(chunk):
            print("{:10.4f} {} {}".format(chunk.time, chunk.direction, line), file=out)
    frames = sum(d.parser.stats.frames for d in decoders.values())
    bad = 0
    for d in decoders.values():
        flags = ", ".join("{} {}".format(v, k) for k, v in d.flags.items())
        print("{} {} frames; {}".format(d.direction, d.parser.stats.frames, flags), file=out)
        bad += d.flags["bad checksums"] + d.flags["bad length bytes"]
    return frames, bad


