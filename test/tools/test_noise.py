"""The odometry's random errors measured by maximum likelihood, as statisticians test an
estimator: runs of the emulated chassis' own physics on a floor of known variances,
seeded; the estimates within a factor of 1.5 of the floor's from 30 runs of each kind,
their 95 % intervals holding the truth about as often as they say."""
from __future__ import annotations

import math
from typing import List, Tuple

from honesty import TRAVEL, TURN, floor
from mctrl_node.core import protocol as p
from mctrl_node.core.kinematics import Geometry
from mctrl_node.core.odometry import Odometry
from mctrl_node.sim.firmware import Firmware
from mctrl_node.tools import noise

GEO = Geometry()
FRAME, TICK = 0.05, 0.005


class Robot:
    """The emulated chassis on its floor, its odometry and the travel it counted."""

    def __init__(self, seed: int, geo: Geometry = GEO) -> None:
        self.fw = Firmware(floor(seed))
        self.odo = Odometry(geo)
        self.odo.update(self.fw.encoders, 0.0)
        self.t = 0.0
        self.steps: List[Tuple[float, float]] = []

    def drive(self, v: float, w: float, seconds: float) -> None:
        left, right = GEO.rpm_for(v, w)
        cmd = p.decode_command(p.encode_command(int(round(left)), int(round(right))))
        r = GEO.wheel_diameter / 2.0
        for _ in range(int(round(seconds / FRAME))):
            self.fw.receive(cmd, self.t)
            for _ in range(int(round(FRAME / TICK))):
                self.t += TICK
                self.fw.advance(self.t)
            before = list(self.odo.wheel_pos)
            self.odo.update(self.fw.encoders, self.t)
            d = [(a - b) * r for a, b in zip(self.odo.wheel_pos, before)]
            self.steps.append(((d[0] + d[2]) / 2.0, (d[1] + d[3]) / 2.0))

    def run(self, observed: Tuple[int, ...]) -> noise.Run:
        self.drive(0.0, 0.0, 0.5)                   # to rest
        true = self.fw.pose
        est = (self.odo.x, self.odo.y, self.odo.theta)
        err = [true.x - est[0], true.y - est[1],
               math.atan2(math.sin(true.theta - est[2]), math.cos(true.theta - est[2]))]
        return noise.Run(self.steps, [err[i] for i in observed], observed)


def out_and_back(seed: int, geo: Geometry = GEO) -> noise.Run:
    """As ``calibrate --noise`` drives it: there and back in reverse, the end point and
    heading measured."""
    r = Robot(seed, geo)
    r.drive(0.4, 0.0, 1.5)
    r.drive(0.0, 0.0, 0.3)
    r.drive(-0.4, 0.0, 1.5)
    return r.run((noise.X, noise.Y, noise.YAW))


def turn(seed: int, geo: Geometry = GEO) -> List[noise.Run]:
    """A turn in place and back, the heading measured after each way: two runs (the
    second's error is what it added to the first's)."""
    r = Robot(seed, geo)
    r.drive(0.0, 1.5, 2.0 * math.pi / 1.5)
    there = r.run((noise.YAW,))
    r.steps = []
    r.drive(0.0, -1.5, 2.0 * math.pi / 1.5)
    back = r.run((noise.YAW,))
    added = back.error[0] - there.error[0]
    return [there, noise.Run(back.steps, [math.atan2(math.sin(added), math.cos(added))],
                             (noise.YAW,))]


def runs(first: int, count: int, geo: Geometry = GEO) -> List[noise.Run]:
    out = [out_and_back(first + k, geo) for k in range(count)]
    for k in range(count):
        out += turn(first + 1000 + k, geo)
    return out


def test_thirty_runs_of_each_find_both_variances_within_a_factor_of_1_5() -> None:
    travel, turned = noise.estimate(runs(100, 30), GEO.track)
    for est, truth in ((travel, TRAVEL), (turned, TURN)):
        assert truth / 1.5 <= est.value <= truth * 1.5, (est, truth)
        assert est.low is not None and est.high is not None
        assert est.low <= truth <= est.high, (est, truth)
        assert est.runs == 90


def test_a_track_a_few_per_cent_off_is_not_taken_for_random_error() -> None:
    """One measured turn on this floor leaves the track ~3 % off; every turn then errs by
    3 % of its angle, the same way each time. Taken for random error, it put the turn's
    variance at 1.2x-2.8x the truth's in 16 seeded sets; fitted as the share it is, it
    leaves the estimate where an exact track does."""
    off = GEO._replace(wheel_separation_multiplier=GEO.wheel_separation_multiplier * 1.03)
    done = runs(100, 30, off)
    travel, turned = noise.estimate(done, off.track)
    for est, truth in ((travel, TRAVEL), (turned, TURN)):
        assert truth / 1.5 <= est.value <= truth * 1.5, (est, truth)
    share = noise.heading_share(done, off.track, travel, turned)
    assert 0.02 < share < 0.04, share           # the track's 3 %, found


def test_the_intervals_hold_the_truth_about_as_often_as_they_say() -> None:
    """Twelve seeded sets of eight runs of each kind: a 95 % interval misses the truth in
    one set of twenty; more than three misses in twelve of either would be 1 in 100."""
    misses = [0, 0]
    for k in range(12):
        for j, (est, truth) in enumerate(zip(noise.estimate(runs(5000 + 100 * k, 8),
                                                             GEO.track), (TRAVEL, TURN))):
            low = 0.0 if est.low is None else est.low            # unbounded below: 0
            high = math.inf if est.high is None else est.high
            misses[j] += not low <= truth <= high
    assert misses[0] <= 3 and misses[1] <= 3, misses


def test_amcl_alphas_follow_the_model() -> None:
    a = noise.amcl_alphas(TRAVEL, TURN, GEO.track)
    assert len(a) == 4 and all(v > 0 for v in a)
    doubled = noise.amcl_alphas(2 * TRAVEL, 2 * TURN, GEO.track)
    assert all(math.isclose(d, 2 * v) for d, v in zip(doubled, a))
