"""The emulated line: frames injected as a controller sends them, commands read back,
and the emulated controller's faults, each with how to cause and cure it."""
from __future__ import annotations

import random
import threading
import time
from typing import Callable, List, Tuple

from helpers import holds_for, send_until, settled, wait_until
from mctrl_node.core import protocol as p
from mctrl_node.sim import emulator


class Repeater:
    """Calls ``send()`` every ``period`` s from a thread of its own until the ``with``
    block ends: a commander that keeps sending, as `rostopic pub -r 10` does."""

    def __init__(self, send: Callable[[], None], period: float = 0.1) -> None:
        self._send = send
        self._period = period
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="test-repeater")

    def _run(self) -> None:
        while not self._stop.is_set():
            self._send()
            self._stop.wait(self._period)

    def __enter__(self) -> "Repeater":
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def inject_all(emu: emulator.Emulator, chunks: List[bytes], count: Callable[[], int],
               want: int) -> None:
    """Write ``chunks`` on the line 20 ms apart, wait until ``count()`` reaches ``want``,
    then 0.3 s in which a message too many would show up (the caller's diff says so)."""
    for chunk in chunks:
        emu.inject(chunk)
        time.sleep(0.02)   # pacing: a controller's bursts, 20 ms apart
    assert wait_until(lambda: count() >= want, 5.0), "{} of {} messages".format(count(), want)
    holds_for(lambda: count() <= want, 0.3)


def unplug_while_driving(emu: emulator.Emulator, send: Callable[[], None]) -> float:
    """The safety table's unplug: a commander drives at 600 RPM, the adapter goes for
    1.5 s while it keeps sending, then it stops and the adapter comes back. Checks that
    the node resumes within 2 s and holds both sides at 0 (the commands it had are stale
    now); returns when the adapter came back."""
    with Repeater(send):
        assert emu.wait_for(lambda: emu.firmware.rpm[0] >= 600, 3.0)
        emu.unplug()
        time.sleep(1.5)   # pacing: the case's 1.5 s unplugged, the commander sending on
    emu.replug()
    t_back = time.monotonic()
    assert emu.wait_for(lambda: len(emu.commands_since(t_back)) > 0, 5.0)
    first = min(r.time for r in emu.received_since(t_back))
    assert first - t_back < 2.0                          # resumed within 2 s
    assert emu.wait_for(lambda: len(emu.commands_since(t_back)) >= 5, 3.0)
    assert set(sides_since(emu, t_back)) == {(0, 0)}     # until a fresh command
    return t_back


def frames_since(emu: emulator.Emulator, t: float) -> List[str]:
    return [p.hexdump(c.encode()) for c in emu.commands_since(t)]


def from_the_stop(emu: emulator.Emulator, t: float) -> List[str]:
    """In wire order, the frames from the first stop after the first moving command
    received at or after ``t``: what the timeout sent and everything after it."""
    moved = emu.commands_from(t, lambda c: not c.is_stop)
    start = next((i for i, c in enumerate(moved) if c.is_stop), len(moved))
    return [p.hexdump(c.encode()) for c in moved[start:]]


def sides_since(emu: emulator.Emulator, t: float) -> List[Tuple[int, int]]:
    return [(c.left_rpm, c.right_rpm) for c in emu.commands_since(t)]


def frames_in_window(emu: emulator.Emulator, start: float, seconds: float,
                     timeout: float = 10.0) -> List[emulator.Received]:
    """The frames the emulator read in ``[start, start + seconds)``, once it has read one
    after that. Frames read in one go share a read time (a pty tells no other), and
    frames written before a moment may be read after it: a rate is counted over a
    window, never taken from the span of the first few frames after a moment."""
    end = start + seconds
    assert emu.wait_for(lambda: bool(emu.received) and emu.received[-1].time >= end,
                        timeout + max(0.0, end - time.monotonic()))
    return [r for r in emu.received_since(start) if r.time < end]


def seeded_stream(seed: int = 20261213, frames: int = 1000,
                  size: int = 2 * 1024 * 1024) -> Tuple[bytes, List[p.Feedback]]:
    """``size`` bytes of seeded random garbage with ``frames`` valid frames at random places."""
    rng = random.Random(seed)
    fbs = [p.make_feedback([rng.getrandbits(32) for _ in range(4)], soc=rng.randrange(101),
                           comm1=rng.randrange(32), temperature=rng.randrange(-40, 80))
           for _ in range(frames)]
    garbage = size - frames * p.FEEDBACK_LEN
    cuts = sorted(rng.randrange(garbage + 1) for _ in range(frames))
    noise = rng.randbytes(garbage) if hasattr(rng, "randbytes") else \
        bytes(rng.getrandbits(8) for _ in range(garbage))
    parts, last = [], 0
    for cut, fb in zip(cuts, fbs):
        parts += [noise[last:cut], p.encode_feedback(fb)]
        last = cut
    parts.append(noise[last:])
    return b"".join(parts), fbs


def matched_both_ways(emu: emulator.Emulator, count: Callable[[], int],
                      timeout: float = 10.0) -> int:
    """Inject a valid feedback frame every 0.1 s until the node's message about it
    reaches this test's subscriber (``count()`` rises), then until no more arrive. The
    two ends learn of each other apart: a subscriber that counts the node's publisher
    (DDS matching, a rospy connection) may not be counted by it yet, and the node
    publishes nothing to nobody. How many frames it took."""
    n0, sent = count(), []
    frame = p.encode_feedback(p.make_feedback())

    def send() -> None:
        emu.inject(frame)
        sent.append(frame)
    assert send_until(send, lambda: count() > n0, timeout, period=0.1), "no message came"
    settled(count)                       # the last probe's message, if it is on its way
    return len(sent)


def emulated_causes(emu: emulator.Emulator) -> List[Tuple[str, Callable[[], object],
                                                          Callable[[], object]]]:
    """Each reason the emulated controller can give (``motion`` keys, in their order),
    with how to cause it and how to cure it: RC, motor driver RF, the bumpers, silence,
    the cable."""
    from mctrl_node.core import motion
    from mctrl_node.core import protocol as p
    fw, faults = emu.firmware, emu.faults
    return [
        (motion.RC_OVERRIDE, lambda: fw.set_rc(True), lambda: fw.set_rc(False)),
        (motion.DRIVER_FAULT, lambda: fw.set_reported(comm1=p.COMM1_DRIVER_BITS[1]),
         lambda: fw.set_reported(comm1=0)),
        (motion.BUMPER_FRONT, lambda: fw.set_reported(obstacle=p.OBST_FRONT),
         lambda: fw.set_reported(obstacle=0)),
        (motion.BUMPER_REAR, lambda: fw.set_reported(obstacle=p.OBST_REAR),
         lambda: fw.set_reported(obstacle=0)),
        (motion.NO_FEEDBACK, lambda: setattr(faults, "silent", True),
         lambda: setattr(faults, "silent", False)),
        (motion.NO_LINK, emu.unplug, emu.replug),
    ]
