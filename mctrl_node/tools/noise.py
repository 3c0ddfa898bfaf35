"""The odometry's random errors measured: ``odom_travel_variance`` and
``odom_turn_variance`` by maximum likelihood from the end points of repeated runs, each
with a 95 % interval, and nav2 AMCL's ``alpha1``-``alpha4`` from the same model.

No ROS, no I/O. A run is the wheel travel the odometry counted frame by frame (as
``umbmark`` replays it) and what was measured at its end against the odometry (x and y
in the start's frame, or the heading, or all three). The covariance the model gives a
run is linear in the two variances (``core.covariance``, propagated from zero along the
run's own steps), so each run's end error is a zero-mean normal of covariance
``travel * A + turn * B`` (plus the measurement's own); the two are the maximum of the
likelihood of every run's error, and each interval is where the profile likelihood
stays within chi-square(1)'s 95 % of it.

What the systematic calibration left is not random: one measured turn on a rough floor
leaves the effective track a few per cent off, and every run's heading then errs by
that share of the angle it counted (the same way each time it turns that way). The
share is estimated with the variances (generalised least squares at each pair, the
restricted likelihood's correction for it), so it is not taken for random error.
"""
from __future__ import annotations

import math
from typing import Callable, List, NamedTuple, Optional, Sequence, Tuple

import numpy
from scipy.optimize import brentq, minimize, minimize_scalar
from scipy.stats import chi2

from ..core.covariance import Block, ErrorModel, propagated
from ..core.kinematics import midpoint_step

#: Which end components a run measured: x, y (m, the start's frame), yaw (rad).
X, Y, YAW = 0, 1, 2
#: The measurement's own variance: a tape or a reference's, m^2 and rad^2.
MEASURED_XY = 1e-6
MEASURED_YAW = 1e-6
#: The intervals' level, and how far (in e-folds) from the estimate they are looked for.
LEVEL = 0.95
SEARCH = 6.0
#: nav2 AMCL's default update thresholds: a filter step every 0.25 m or 0.2 rad.
AMCL_D, AMCL_A = 0.25, 0.2


class Run(NamedTuple):
    """One run: the (left, right) travel counted per frame (m), the measured end less
    the odometry's end for each of ``observed`` (X, Y, YAW)."""

    steps: Sequence[Tuple[float, float]]
    error: Sequence[float]
    observed: Sequence[int]


class Estimate(NamedTuple):
    """A variance, its 95 % interval (None where the runs do not bound it), the runs."""

    value: float
    low: Optional[float]
    high: Optional[float]
    runs: int


def growth(steps: Sequence[Tuple[float, float]], track: float,
           model: ErrorModel) -> List[Block]:
    """The covariance after each of the run's steps, propagated from zero as the node's
    odometry propagates it (``core.covariance``)."""
    c, th, out = Block(0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0, []
    for dl, dr in steps:
        th, ds, dth, mid = midpoint_step(0.0, 0.0, th, dl, dr, track)[2:]
        c = propagated(c, ds, dth, mid, dl, dr, track, model)
        out.append(c)
    return out


def matrix(c: Block) -> numpy.ndarray:
    return numpy.array([[c.xx, c.xy, c.xt], [c.xy, c.yy, c.yt], [c.xt, c.yt, c.tt]])


def unit_blocks(steps: Sequence[Tuple[float, float]], track: float
                ) -> Tuple[numpy.ndarray, numpy.ndarray]:
    """The run's end covariance for a unit travel variance, and for a unit turn one."""
    zero = Block(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ends = [(growth(steps, track, model) or [zero])[-1]
            for model in (ErrorModel(1.0, 0.0), ErrorModel(0.0, 1.0))]
    return matrix(ends[0]), matrix(ends[1])


def measurement(observed: Sequence[int]) -> numpy.ndarray:
    """The measurement's own covariance of the ``observed`` components."""
    return numpy.diag([MEASURED_YAW if i == YAW else MEASURED_XY for i in observed])


def predicted(run: Run, track: float, travel: float, turn: float) -> numpy.ndarray:
    """The model's covariance of the run's measured components at these variances, the
    measurement's own included: what its error is a draw of."""
    a, b = unit_blocks(run.steps, track)
    o = list(run.observed)
    return travel * a[numpy.ix_(o, o)] + turn * b[numpy.ix_(o, o)] + measurement(o)


def counted_turn(steps: Sequence[Tuple[float, float]], track: float) -> float:
    """The heading change the odometry counted over a run, rad."""
    return sum(dr - dl for dl, dr in steps) / track


class Likelihood:
    """The runs' negative log-likelihood of (log travel, log turn), the track's
    residual share (``share``) profiled out."""

    def __init__(self, runs: Sequence[Run], track: float) -> None:
        self.parts = []
        for run in runs:
            a, b = unit_blocks(run.steps, track)
            o = list(run.observed)
            r = measurement(o)
            g = numpy.array([counted_turn(run.steps, track) if i == YAW else 0.0 for i in o])
            self.parts.append((a[numpy.ix_(o, o)], b[numpy.ix_(o, o)], r,
                               numpy.array(run.error, dtype=float), g))

    def __call__(self, logs: Sequence[float]) -> float:
        return self._fit(logs)[0]

    def share(self, logs: Sequence[float]) -> float:
        """The heading's systematic error per radian counted at these variances."""
        return self._fit(logs)[1]

    def _fit(self, logs: Sequence[float]) -> Tuple[float, float]:
        ks, kt = math.exp(logs[0]), math.exp(logs[1])
        logdets = ee = ge = gg = 0.0     # sums over the runs of e'S^-1e, g'S^-1e, g'S^-1g
        for a, b, r, e, g in self.parts:
            s = ks * a + kt * b + r
            sign, logdet = numpy.linalg.slogdet(s)
            if sign <= 0:
                return float("inf"), 0.0
            se, sg = numpy.linalg.solve(s, numpy.stack([e, g], axis=1)).T
            logdets += logdet
            ee, ge, gg = ee + float(e @ se), ge + float(g @ se), gg + float(g @ sg)
        if gg <= 0.0:                    # no run turned: nothing to fit
            return 0.5 * (logdets + ee), 0.0
        share = ge / gg
        # sum of (e - g share)' S^-1 (e - g share), and the restricted likelihood's term
        # for the one parameter fitted
        return 0.5 * (logdets + ee - share * ge + math.log(gg)), share


def estimate(runs: Sequence[Run], track: float) -> Tuple[Estimate, Estimate]:
    """The maximum-likelihood travel and turn variances, each with its interval."""
    nll = Likelihood(runs, track)
    start = [math.log(1e-3), math.log(1e-2)]
    best = minimize(nll, start, method="Nelder-Mead",
                    options={"xatol": 1e-4, "fatol": 1e-6, "maxiter": 2000})
    best = minimize(nll, best.x, method="Nelder-Mead",
                    options={"xatol": 1e-5, "fatol": 1e-8, "maxiter": 2000})
    rise = chi2.ppf(LEVEL, 1) / 2.0
    out = []
    for j in (0, 1):
        def profile(v: float, j: int = j) -> float:
            def other(u: float) -> float:
                logs = [v, u] if j == 0 else [u, v]
                return nll(logs)
            got = minimize_scalar(other, bracket=(best.x[1 - j] - 1.0, best.x[1 - j] + 1.0))
            return float(got.fun) - float(best.fun) - rise
        low = _edge(profile, best.x[j], -SEARCH)
        high = _edge(profile, best.x[j], SEARCH)
        out.append(Estimate(math.exp(best.x[j]), low, high, len(runs)))
    return out[0], out[1]


def heading_share(runs: Sequence[Run], track: float, travel: Estimate,
                  turn: Estimate) -> float:
    """The heading's systematic error per radian counted, at ``estimate``'s variances."""
    return Likelihood(runs, track).share([math.log(travel.value), math.log(turn.value)])


def _edge(profile: Callable[[float], float], at: float, reach: float) -> Optional[float]:
    """Where the profile climbs through zero between ``at`` and ``at + reach``."""
    far = at + reach
    if not profile(far) > 0:
        return None
    return math.exp(brentq(profile, min(at, far), max(at, far)))


def amcl_alphas(travel: float, turn: float, track: float) -> List[float]:
    """nav2 AMCL's differential motion model's alpha1-alpha4 for these variances at its
    default update thresholds: each the model's variance of that step over its square
    (alpha1 rotation from rotation, alpha2 rotation from translation, alpha3
    translation from translation, alpha4 translation from rotation)."""
    d, a = AMCL_D, AMCL_A
    rot_from_rot = (turn + travel / track) * a           # a turn in place of a rad
    rot_from_trans = 2.0 * travel * d / (track * track)  # a straight run of d m
    trans_from_trans = travel * d / 2.0
    trans_from_rot = travel * a * track / 4.0
    return [rot_from_rot / (a * a), rot_from_trans / (d * d), trans_from_trans / (d * d),
            trans_from_rot / (a * a)]
