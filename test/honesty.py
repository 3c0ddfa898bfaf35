"""The odometry's honesty, judged as statisticians judge an estimator: random drives
of an emulated chassis whose floor adds random errors, and the normalized estimation
error squared (NEES, Bar-Shalom, Li and Kirubarajan) of each end pose against the
truth, weighed by the covariance the odometry published. ROS-free."""
from __future__ import annotations

import math
import os
import random
from typing import Callable, Dict, List, Sequence, Tuple

import numpy
from scipy.stats import chi2

from mctrl_node.core.covariance import Block
from mctrl_node.sim.firmware import Pose
from mctrl_node.sim.truth import Truth

#: The floor's errors (m^2 per metre a side travels, rad^2 per radian turned): large
#: enough that the encoders' whole counts do not matter beside them.
TRAVEL, TURN = 1e-3, 5e-3
#: x, y and yaw.
DOF = 3
#: The two-sided level of the consistency test: the suite runs on every change, and a
#: 95 % test would fail one consistent run in twenty.
LEVEL = 0.999


def floor(seed: int) -> Truth:
    return Truth(floor_travel_variance=TRAVEL, floor_turn_variance=TURN, floor_seed=seed)


def plan(seed: int, seconds: float) -> List[Tuple[float, float, float]]:
    """Random driving: (v m/s, w rad/s, how long s) segments, ``seconds`` in all."""
    rng = random.Random(seed)
    out: List[Tuple[float, float, float]] = []
    left = seconds
    while left > 0:
        d = min(left, rng.uniform(0.3, 0.8))
        out.append((rng.uniform(-0.4, 0.4), rng.uniform(-1.5, 1.5), d))
        left -= d
    return out


def relative(start: Pose, end: Pose) -> Tuple[float, float, float]:
    """``end`` in the frame of ``start``: what an odometry reset at ``start`` says."""
    dx, dy = end.x - start.x, end.y - start.y
    c, s = math.cos(start.theta), math.sin(start.theta)
    th = end.theta - start.theta
    return c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(th), math.cos(th))


def nees(true: Sequence[float], est: Sequence[float], cov: numpy.ndarray) -> float:
    e = numpy.array([true[0] - est[0], true[1] - est[1],
                     math.atan2(math.sin(true[2] - est[2]), math.cos(true[2] - est[2]))])
    return float(e @ numpy.linalg.solve(cov, e))


def block(c: Block) -> numpy.ndarray:
    return numpy.array([[c.xx, c.xy, c.xt], [c.xy, c.yy, c.yt], [c.xt, c.yt, c.tt]])


def from_covariance(cov36: Sequence[float]) -> numpy.ndarray:
    """The x/y/yaw block of an Odometry message's 6x6 row-major pose covariance."""
    idx = (0, 1, 5)
    return numpy.array([[cov36[6 * r + c] for c in idx] for r in idx])


def bounds(runs: int) -> Tuple[float, float]:
    """The mean NEES of ``runs`` a consistent estimator keeps within, at ``LEVEL``."""
    tail = (1.0 - LEVEL) / 2.0
    return (chi2.ppf(tail, DOF * runs) / runs, chi2.ppf(1.0 - tail, DOF * runs) / runs)


class Drives:
    """Random drives of a node's chassis, each from ``reset_odometry``, each end pose
    against the emulated truth: what the NEES test needs of a ROS generation, given how
    it resets, commands, and reads the latest odometry (pose, yaw, 6x6 covariance)."""

    def __init__(self, emu, reset, command, latest, still_for: float = 0.6) -> None:
        self.emu, self.reset, self.command, self.latest = emu, reset, command, latest
        self.still_for = still_for
        self.values: List[float] = []
        self._before: Tuple[float, ...] = ()

    def run(self, seed: int, seconds: float) -> float:
        from helpers import wait_until
        self.reset()
        assert wait_until(lambda: self._is_reset(), 10.0), "no odometry reset"
        start = self.emu.firmware.pose
        for v, w, d in plan(seed, seconds):
            self.command(v, w, d)
        self.command(0.0, 0.0, self.still_for)
        assert wait_until(lambda: self.emu.firmware.rpm == [0.0, 0.0] and self._at_rest(),
                          15.0), "the odometry did not come to rest: {} after {}".format(
                              self.latest()[:3], self._before)
        x, y, th, cov = self.latest()
        value = nees(relative(start, self.emu.firmware.pose), (x, y, th),
                     from_covariance(cov))
        self.values.append(value)
        return value

    def _is_reset(self) -> bool:
        x, y, _, cov = self.latest()
        return x == 0.0 and y == 0.0 and cov[0] <= 1e-8

    def _at_rest(self) -> bool:
        """The pose the same over three frames' time (to a micrometre and a microradian:
        a frame of the stop's last counts may still be on its way)."""
        import time
        first = self._before = self.latest()[:3]
        time.sleep(0.15)     # pacing: three frames at 20 Hz
        return all(abs(a - b) < 1e-6 for a, b in zip(self.latest()[:3], first))

    def mean(self) -> float:
        return sum(self.values) / len(self.values)


#: The stamp test's chassis: an FTDI adapter's default latency timer (16 ms) on a
#: 115200 baud line.
ADAPTER = Truth(adapter_latency=0.016, line_baud=115200)
#: The node held up this long once a second (a busy robot computer).
HOLD = 0.15


class Holder:
    """SIGSTOP and SIGCONT to a process group: held ``HOLD`` s once a second, from a
    thread of its own until ``stop``."""

    def __init__(self, pgid: int) -> None:
        import threading
        self.pgid = pgid
        self._stop = threading.Event()
        self.holds = 0
        self._thread = threading.Thread(target=self._run, name="test-holder")
        self._thread.start()

    def _run(self) -> None:
        import os
        import signal
        while not self._stop.wait(1.0 - HOLD):
            os.killpg(self.pgid, signal.SIGSTOP)
            self._stop.wait(HOLD)
            os.killpg(self.pgid, signal.SIGCONT)
            self.holds += 1

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()


def stamp_errors(stamps: Sequence[Tuple[float, Tuple[int, ...]]], made,
                 after: float) -> List[float]:
    """Each stamp (wall s, with the frame's encoders) less when the emulated controller
    made that frame (``Emulator.made``, monotonic), for frames made after ``after``
    (monotonic): frames are told apart by their counts, so the chassis must be moving."""
    import time
    to_wall = time.time() - time.monotonic()
    when: Dict[Tuple[int, ...], float] = {}
    seen: Dict[Tuple[int, ...], int] = {}
    for m in made:
        when.setdefault(m.feedback.encoders, m.time)
        seen[m.feedback.encoders] = seen.get(m.feedback.encoders, 0) + 1
    return [stamp - (when[enc] + to_wall) for stamp, enc in stamps
            if seen.get(enc) == 1 and when[enc] > after]     # only frames told apart


#: The stamps' spread is judged p1 to p99 within 4 ms by ``make soak`` (30 s, alone on
#: the machine); ``make test``, beside the rest of the suite on two cores, judges p5 to
#: p95 within 8 ms (stamped when read, the holds alone would put p95 near 0.1 s).
SOAK = os.environ.get("MCTRL_SOAK") == "1"
TAIL = 1.0 if SOAK else 5.0
#: Bounds of the stamps: their spread and how far their median may be from the truth, s.
SPREAD, MEDIAN = (0.004 if SOAK else 0.008), 0.008


#: How long the commander drives while the node is held up, and from when the frames
#: count (s after the holds began: the line known, and refitted).
DRIVE_S = 30.0 if SOAK else 8.0
LEARNT = 3.0


def held_drive(pgid: int, command: Callable[[], None]) -> Tuple[float, int]:
    """``command()`` every 50 ms for ``DRIVE_S`` while the process group ``pgid`` is
    held up ``HOLD`` s once a second: (when it began, monotonic; how many holds)."""
    import time
    t0 = time.monotonic()
    holder = Holder(pgid)
    try:
        while time.monotonic() < t0 + DRIVE_S:
            command()
            time.sleep(0.05)     # pacing: a commander at 20 Hz
    finally:
        holder.stop()
    return t0, holder.holds


def timer_skips(made, after: float) -> List[Tuple[float, float]]:
    """Where the emulated controller's timer skipped frames after ``after`` (monotonic):
    (when, the gap s). Its thread, held up in the test process for longer than
    ``emulator.CATCH_UP``, skips them as no real controller does, and the frames after
    the gap are then a truth the node cannot be judged against."""
    times = [m.time for m in made if m.time > after]
    gaps = [b - a for a, b in zip(times, times[1:])]
    if not gaps:
        return []
    period = float(numpy.median(gaps))
    return [(a, b - a) for a, b in zip(times, times[1:]) if b - a > 1.5 * period]


def check_stamps(frames: Sequence[Tuple[float, Tuple[int, ...]]], odoms: Sequence[float],
                 made, since: float, holds: int) -> None:
    """The stamps of ``frames`` (DriverEncounterS: wall s, the counts) against when the
    emulated controller made them, and ``odoms``' stamps against theirs."""
    skips = timer_skips(made, since)
    assert not skips, (
        "the emulated controller skipped frames, its thread held up in the test process "
        "(gaps of {} s, from {:.1f} s into the drive): the truth is off, not the stamps; "
        "run the test alone".format(", ".join("{:.2f}".format(g) for _, g in skips[:3]),
                                    skips[0][0] - since))
    errors = stamp_errors(frames, made, since + LEARNT)
    assert len(errors) > 0.5 * (DRIVE_S - LEARNT) * 20, len(errors)
    low, median, high = spread(errors)
    print("stamp - true time: p{0:g} {1:.2f} ms, median {2:.2f} ms, p{3:g} {4:.2f} ms over "
          "{5} frames".format(TAIL, low * 1e3, median * 1e3, 100 - TAIL, high * 1e3,
                              len(errors)))
    assert abs(median) <= MEDIAN, (low, median, high)
    assert high - low <= SPREAD, (low, median, high)
    stamps = [s for s, _ in frames]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    # odom's stamps are its frames': those of the frames both subscriptions saw (one
    # connects, and is unregistered, before the other)
    both = [o for o in odoms if stamps[0] <= o <= stamps[-1]]
    assert set(both) <= set(stamps), sorted(set(both) - set(stamps))[:5]
    assert len(both) > 0.8 * len(stamps), (len(both), len(stamps))
    assert holds >= DRIVE_S - 2


def spread(errors: Sequence[float]) -> Tuple[float, float, float]:
    """(low tail, median, high tail) of ``errors``: p1 / p99 under make soak, p5 / p95
    in make test."""
    values = numpy.array(errors)
    return (float(numpy.percentile(values, TAIL)), float(numpy.median(values)),
            float(numpy.percentile(values, 100.0 - TAIL)))
