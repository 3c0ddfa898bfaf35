"""Borenstein and Feng's UMBmark, solved: the two systematic errors of a differential
(here skid-steer) base from the end points of squares driven by its own odometry.

No ROS, no I/O. Type A is the effective track's error ``e_b`` (true track / the one the
odometry uses), type B the ratio of the right wheels' diameter to the left ones'
``e_d``. The paper solves them in closed form for small errors; here the same error
model is fitted by least squares to every run's end point, replaying the wheel travel
the run actually counted frame by frame, so that neither the size of the errors nor the
controller's overshoot bends the answer.
"""
from __future__ import annotations

import math
from typing import List, NamedTuple, Sequence, Tuple

import numpy

from ..core.kinematics import midpoint_step

#: Gauss-Newton: steps at most, the finite difference, and when it has converged.
ITERATIONS = 20
DELTA = 1e-6
CONVERGED = 1e-10


class Run(NamedTuple):
    """One square: the wheel travel counted per frame, physical (left, right) in m with
    the odometry's scale, and where the robot really stopped (x forward, y left of the
    start point in the start heading, m)."""

    steps: Sequence[Tuple[float, float]]
    end: Tuple[float, float]


class Errors(NamedTuple):
    """Type B (``e_d`` = right/left diameter) and type A (``e_b`` = true/odometry track)."""

    e_d: float
    e_b: float

    @property
    def left(self) -> float:
        """The left wheels' travel factor (the mean of both sides stays 1)."""
        return 2.0 / (self.e_d + 1.0)

    @property
    def right(self) -> float:
        return 2.0 * self.e_d / (self.e_d + 1.0)


def replay(steps: Sequence[Tuple[float, float]], track: float,
           errors: Errors) -> Tuple[float, float]:
    """Where the counted travel takes a robot with these errors (start frame, m)."""
    x = y = th = 0.0
    kl, kr, b = errors.left, errors.right, track * errors.e_b
    for dl, dr in steps:
        x, y, th = midpoint_step(x, y, th, dl * kl, dr * kr, b)[:3]
    return x, y


def residuals(runs: Sequence[Run], track: float, errors: Errors) -> List[float]:
    out: List[float] = []
    for run in runs:
        x, y = replay(run.steps, track, errors)
        out += [x - run.end[0], y - run.end[1]]
    return out


def solve(runs: Sequence[Run], track: float) -> Errors:
    """The errors that best explain every run's end point: Gauss-Newton, each step
    numpy's least-squares solve of the residuals' forward-difference Jacobian."""
    est = numpy.array([1.0, 1.0])
    for _ in range(ITERATIONS):
        r0 = numpy.array(residuals(runs, track, Errors(*est)))
        jac = numpy.empty((len(r0), 2))
        for k in range(2):
            moved = est.copy()
            moved[k] += DELTA
            jac[:, k] = (numpy.array(residuals(runs, track, Errors(*moved))) - r0) / DELTA
        step, *_ = numpy.linalg.lstsq(jac, r0, rcond=None)
        est = est - step
        if float(step @ step) < CONVERGED:
            break
    return Errors(float(est[0]), float(est[1]))


def centroid(ends: Sequence[Tuple[float, float]]) -> Tuple[float, float]:
    return (sum(e[0] for e in ends) / len(ends), sum(e[1] for e in ends) / len(ends))


def e_max(cw: Sequence[Tuple[float, float]], ccw: Sequence[Tuple[float, float]]) -> float:
    """UMBmark's measure of systematic odometry error: the larger distance of the two
    directions' centroids of return-position errors from the start, m."""
    return max(math.hypot(*centroid(cw)), math.hypot(*centroid(ccw)))
