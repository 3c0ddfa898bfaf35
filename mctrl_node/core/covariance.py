"""How wrong the odometry may be: its pose covariance propagated frame by frame from an
error model of the wheels, and its twist covariance from the same model. No ROS.

The model (Chong and Kleeman 1997; Siegwart, Nourbakhsh and Scaramuzza's error model
for odometric position estimation): each side's travel errs by a random walk of
variance ``travel`` (m^2 per metre that side travels), and the heading by another of
variance ``turn`` (rad^2 per radian turned: a skid-steer's slipping turns). Each frame's
motion (the midpoint step of ``odometry``) carries the covariance through its
Jacobians: the x/y/yaw block with its correlations, on the effective track. The numbers
are kept as the six of the symmetric block, in plain floats: a frame costs tens of
multiplications and one new tuple (``propagated`` returns the next block).
"""
from __future__ import annotations

import math
from typing import NamedTuple, Tuple

#: Each x, y and yaw variance after a reset: zero would leave the block singular.
FLOOR = 1e-9
#: A skid-steer's lateral speed is measured as zero; its variance, (m/s)^2, is small.
LATERAL_SPEED_VARIANCE = 1e-4


class ErrorModel(NamedTuple):
    """The random errors of the wheels: m^2 per metre a side travels, rad^2 per radian
    turned."""

    travel: float
    turn: float


#: No random error at all (the tools' odometry, which judges no covariance).
NO_ERRORS = ErrorModel(0.0, 0.0)


class Block(NamedTuple):
    """The symmetric x/y/yaw covariance: xx, xy, xyaw, yy, yyaw, yawyaw."""

    xx: float
    xy: float
    xt: float
    yy: float
    yt: float
    tt: float


ZERO = Block(FLOOR, 0.0, 0.0, FLOOR, 0.0, FLOOR)


def propagated(c: Block, ds: float, dth: float, mid: float, dl: float, dr: float,
               track: float, model: ErrorModel) -> Block:
    """The covariance after one midpoint step: ``ds`` forward along ``mid``, ``dth``
    turned, the sides travelling ``dl`` and ``dr`` on ``track``. (Unpacked into
    locals: it runs for every frame.)"""
    xx, xy, xt, yy, yt, tt = c
    travel, turn = model
    sin, cos = math.sin(mid), math.cos(mid)
    p, q = -ds * sin, ds * cos                    # d(x, y) / d(yaw before the step)
    # the pose's own uncertainty carried through the step
    xx += 2.0 * p * xt + p * p * tt
    xy += p * yt + q * xt + p * q * tt
    yy += 2.0 * q * yt + q * q * tt
    xt += p * tt
    yt += q * tt
    # each side's travel: d(x, y, yaw) / d(dr) and / d(dl)
    k = ds / (2.0 * track)
    xr, xl = 0.5 * cos - k * sin, 0.5 * cos + k * sin
    yr, yl = 0.5 * sin + k * cos, 0.5 * sin - k * cos
    vr, vl = travel * abs(dr), travel * abs(dl)
    # the heading's own slip: d(x, y, yaw) / d(yaw's error) = (p / 2, q / 2, 1)
    vt = turn * abs(dth)
    gx, gy = 0.5 * p, 0.5 * q
    return Block(xx + xr * xr * vr + xl * xl * vl + gx * gx * vt,
                 xy + xr * yr * vr + xl * yl * vl + gx * gy * vt,
                 xt + (xr * vr - xl * vl) / track + gx * vt,
                 yy + yr * yr * vr + yl * yl * vl + gy * gy * vt,
                 yt + (yr * vr - yl * vl) / track + gy * vt,
                 tt + (vr + vl) / (track * track) + vt)


def twist_variances(span: float, left: float, right: float, turned: float, track: float,
                    count: float, model: ErrorModel) -> Tuple[float, float]:
    """The variances of the forward speed and the yaw rate taken over ``span`` s in
    which the sides travelled ``left`` and ``right`` m (each step's size summed) and
    the robot turned ``turned`` rad: the model's errors over the window, and the
    encoders' whole counts (``count`` m of a side's travel per count) at its two ends."""
    counted = count * count / 12.0              # a side's travel: two wheels, two ends
    travel = model.travel * (abs(left) + abs(right))
    v = (travel / 4.0 + counted / 2.0) / (span * span)
    w = (travel / (track * track) + model.turn * abs(turned) +
         2.0 * counted / (track * track)) / (span * span)
    return v, w
