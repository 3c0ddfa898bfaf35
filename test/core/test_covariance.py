"""The odometry's covariance: propagated from the error model, consistent with the
errors an emulated chassis whose floor adds random ones really makes (many seeded runs,
the NEES test), and as a navigation stack needs it: finite, symmetric, growing with
travel and turns, not while standing, back to its start on a reset."""
from __future__ import annotations

import math
from typing import List

import numpy
import pytest

from honesty import TRAVEL, TURN, block, bounds, floor, nees, plan
from mctrl_node.core import protocol as p
from mctrl_node.core.covariance import FLOOR, ZERO, ErrorModel
from mctrl_node.core.kinematics import Geometry
from mctrl_node.core.odometry import Odometry
from mctrl_node.sim.firmware import Firmware

FRAME = 0.05        # s between feedback frames
TICK = 0.005        # the emulated chassis' step


def drive(fw: Firmware, odo: Odometry, v: float, w: float, seconds: float, t: float) -> float:
    """Command (v, w) for ``seconds`` from ``t``, a frame every ``FRAME``; the end time."""
    left, right = Geometry().rpm_for(v, w)
    cmd = p.decode_command(p.encode_command(int(round(left)), int(round(right))))
    for _ in range(int(round(seconds / FRAME))):
        fw.receive(cmd, t)
        for _ in range(int(round(FRAME / TICK))):
            t += TICK
            fw.advance(t)
        odo.update(fw.encoders, t)
    return t


def random_run(seed: int, seconds: float = 2.0) -> float:
    fw = Firmware(floor(seed))
    odo = Odometry(Geometry(), model=ErrorModel(TRAVEL, TURN))
    odo.update(fw.encoders, 0.0)
    t = 0.0
    for v, w, d in plan(seed + 7919, seconds):
        t = drive(fw, odo, v, w, d, t)
    drive(fw, odo, 0.0, 0.0, 0.5, t)                 # to rest
    return nees(fw.pose, (odo.x, odo.y, odo.theta), block(odo.cov))


def test_the_covariance_is_consistent_with_the_errors_the_floor_makes() -> None:
    """300 seeded random drives against the emulated chassis' own physics: the mean
    NEES lies within the chi-square bounds of a consistent estimator. A model half or
    twice as large falls far outside them (checked below)."""
    runs = [random_run(seed) for seed in range(300)]
    lo, hi = bounds(len(runs))
    assert lo <= sum(runs) / len(runs) <= hi, (sum(runs) / len(runs), lo, hi)


@pytest.mark.parametrize("scale", [0.5, 2.0])
def test_a_wrong_model_fails_the_consistency_test(scale: float) -> None:
    def run(seed: int) -> float:
        fw = Firmware(floor(seed))
        odo = Odometry(Geometry(), model=ErrorModel(TRAVEL * scale, TURN * scale))
        odo.update(fw.encoders, 0.0)
        t = 0.0
        for v, w, d in plan(seed + 7919, 2.0):
            t = drive(fw, odo, v, w, d, t)
        drive(fw, odo, 0.0, 0.0, 0.5, t)
        return nees(fw.pose, (odo.x, odo.y, odo.theta), block(odo.cov))
    runs = [run(seed) for seed in range(100)]
    lo, hi = bounds(len(runs))
    assert not lo <= sum(runs) / len(runs) <= hi


def test_it_grows_with_travel_and_turns_not_while_standing_and_resets() -> None:
    fw = Firmware(floor(1))
    odo = Odometry(Geometry(), model=ErrorModel(TRAVEL, TURN))
    odo.update(fw.encoders, 0.0)
    assert odo.cov == ZERO
    seen: List[numpy.ndarray] = []
    t = 0.0
    for v, w in ((0.3, 0.0), (0.0, 1.0), (0.2, -0.5)):
        t = drive(fw, odo, v, w, 1.0, t)
        seen.append(block(odo.cov))
    for a, b in zip(seen, seen[1:]):
        assert numpy.all(numpy.diag(b) > numpy.diag(a))            # each leg adds
    for m in seen:
        assert numpy.allclose(m, m.T) and numpy.all(numpy.linalg.eigvalsh(m) > 0)
        assert numpy.all(numpy.isfinite(m)) and numpy.all(numpy.diag(m) < 1e10)
    t = drive(fw, odo, 0.0, 0.0, 0.5, t)                           # come to rest
    still = odo.cov
    drive(fw, odo, 0.0, 0.0, 2.0, t)
    assert odo.cov == still                                         # standing: no growth
    odo.reset()
    assert odo.cov == ZERO and max(ZERO.xx, ZERO.yy, ZERO.tt) <= 1e-8 and FLOOR > 0


def test_the_twist_variances_are_never_zero_and_grow_with_speed() -> None:
    fw = Firmware(floor(2))
    odo = Odometry(Geometry(), model=ErrorModel(TRAVEL, TURN))
    odo.update(fw.encoders, 0.0)
    t = drive(fw, odo, 0.0, 0.0, 0.5, 0.0)
    rest = (odo.var_v, odo.var_w)
    assert rest[0] > 0 and rest[1] > 0                              # the counts' own
    drive(fw, odo, 0.4, 1.0, 1.0, t)
    assert odo.var_v > rest[0] and odo.var_w > rest[1]
    assert math.isfinite(odo.var_v) and math.isfinite(odo.var_w)
