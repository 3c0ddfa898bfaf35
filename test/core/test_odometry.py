"""Dead reckoning from the encoder counts: travel, turns, the wrap, implausible jumps,
and frames that arrive together because the reader was late."""
from __future__ import annotations

import math
from typing import List, Optional, Sequence

import pytest

from mctrl_node.core.kinematics import Geometry
from mctrl_node.core.odometry import VELOCITY_WINDOW, Odometry, OdomState

GEO = Geometry()
MM = GEO.mm_per_count / 1000.0      # m per count


def counts_for(left_m: float, right_m: float) -> List[int]:
    return [round(left_m / MM), round(right_m / MM)] * 2      # LF RF LB RB


def drive(odo: Odometry, frames: Sequence[Sequence[int]], times: Sequence[float]
          ) -> List[Optional[OdomState]]:
    return [odo.update(c, t) for c, t in zip(frames, times)]


def straight(speed: float, rate: float, n: int) -> List[List[int]]:
    """Counts of ``n + 1`` frames ``1/rate`` s apart, both sides at ``speed`` m/s."""
    return [counts_for(speed * i / rate, speed * i / rate) for i in range(n + 1)]


def test_straight_travel_and_velocity() -> None:
    odo = Odometry(GEO)
    states = drive(odo, straight(0.5, 20.0, 40), [i / 20.0 for i in range(41)])
    assert states[0] is None                                  # the first frame is the origin
    last = states[-1]
    assert last is not None
    assert last.x == pytest.approx(1.0, abs=2 * MM) and abs(last.y) < 1e-9
    assert last.v == pytest.approx(0.5, rel=0.02) and last.w == pytest.approx(0.0, abs=1e-9)
    radius = GEO.wheel_diameter / 2.0
    assert last.wheel_pos[0] == pytest.approx(1.0 / radius, rel=1e-3)
    assert last.wheel_vel[0] == pytest.approx(0.5 / radius, rel=0.02)
    assert odo.dropped == 0


def test_turning_in_place() -> None:
    odo = Odometry(GEO)
    arc = math.pi / 2 * GEO.track / 2.0         # each side's travel for a quarter turn
    frames = [counts_for(-arc * i / 20, arc * i / 20) for i in range(21)]
    last = drive(odo, frames, [i / 20.0 for i in range(21)])[-1]
    assert last is not None
    assert last.theta == pytest.approx(math.pi / 2, abs=0.01)
    assert math.hypot(last.x, last.y) < 2 * MM


def test_the_counter_wrap_is_no_jump() -> None:
    odo = Odometry(GEO)
    start = 2 ** 32 - 100
    frames = [[(start + 50 * i) % 2 ** 32] * 4 for i in range(5)]
    last = drive(odo, frames, [i / 20.0 for i in range(5)])[-1]
    assert last is not None and last.x == pytest.approx(200 * MM)
    assert odo.dropped == 0


def test_directions_make_forward_forward() -> None:
    odo = Odometry(GEO, left_dir=-1, right_dir=1)
    frames = [[-100 * i, 100 * i, -100 * i, 100 * i] for i in range(5)]
    last = drive(odo, frames, [i / 20.0 for i in range(5)])[-1]
    assert last is not None and last.x == pytest.approx(400 * MM) and abs(last.theta) < 1e-9


def test_an_implausible_jump_is_dropped_and_counted() -> None:
    odo = Odometry(GEO)
    frames = straight(0.5, 20.0, 4)                   # 25 mm a frame
    frames.insert(3, [10 ** 8] * 4)                   # a controller reset or a bad frame
    states = drive(odo, frames, [i / 20.0 for i in range(len(frames))])
    assert states[3] is None and states[4] is None     # to the jump, and back from it
    assert odo.dropped == 2
    last = states[-1]
    assert last is not None and last.x == pytest.approx(3 * 0.025, abs=2 * MM)


def test_frames_read_together_keep_all_their_travel() -> None:
    """A reader late by 0.3 s finds six frames queued; they share one arrival time. The
    travel in them is real: none is dropped, and the velocity shows no spike."""
    odo = Odometry(GEO)
    rate, speed = 20.0, 1.0
    frames = straight(speed, rate, 60)
    times = [i / rate for i in range(61)]
    for i in range(20, 26):
        times[i] = 25 / rate                          # frames 20..25 all read at 1.25 s
    states = drive(odo, frames, times)
    assert odo.dropped == 0
    last = states[-1]
    assert last is not None and last.x == pytest.approx(3.0, abs=2 * MM)
    vs = [s.v for s in states[1:] if s is not None]
    assert max(vs) < 1.5 * speed
    assert all(s.wheel_vel[0] > 0 for s in states[30:] if s is not None)
    assert last.v == pytest.approx(speed, rel=0.02)


def test_velocity_is_travel_over_the_window_and_falls_to_zero_when_stopped() -> None:
    odo = Odometry(GEO)
    rate = 50.0
    frames = straight(0.4, rate, 50) + [counts_for(0.4, 0.4)] * 20
    states = drive(odo, frames, [i / rate for i in range(len(frames))])
    assert states[50] is not None and states[50].v == pytest.approx(0.4, rel=0.02)
    # still: at most one window after the last travel, the velocity is 0
    after = int(round((VELOCITY_WINDOW + 2 / rate) * rate))
    stopped = states[50 + after]
    assert stopped is not None and stopped.v == 0.0 and stopped.wheel_vel == (0.0,) * 4


def test_reset_zeroes_the_pose_and_keeps_counting_from_here() -> None:
    odo = Odometry(GEO)
    drive(odo, straight(0.5, 20.0, 10), [i / 20.0 for i in range(11)])
    odo.reset()
    frames = straight(0.5, 20.0, 20)[10:]
    last = drive(odo, frames, [i / 20.0 for i in range(10, 21)])[-1]
    assert last is not None and last.x == pytest.approx(0.25, abs=2 * MM)
    assert last.wheel_pos[0] == pytest.approx(0.25 / (GEO.wheel_diameter / 2.0), rel=1e-2)


def test_swapped_sides_read_address_100s_wheels_as_the_right_side() -> None:
    """swap_sides: fields LF/LB (address 100) are the right wheels; the directions stay
    the addresses'; joint positions come out in the physical order."""
    odo = Odometry(GEO, swap_sides=True, left_dir=-1)
    a100, a101 = -0.4, 0.2     # address 100's wheels count backward: left_dir -1 turns them
    frames = [[round(a100 * i / 10 / MM), round(a101 * i / 10 / MM)] * 2 for i in range(11)]
    last = drive(odo, frames, [i / 10.0 for i in range(11)])[-1]
    # physical right travelled +0.4 m, physical left +0.2 m: forward, turning left
    assert last.x > 0 and last.theta == pytest.approx((0.4 - 0.2) / GEO.track, rel=1e-3)
    radius = GEO.wheel_diameter / 2.0
    assert last.wheel_pos[0] == pytest.approx(0.2 / radius, rel=1e-3)     # LF: address 101
    assert last.wheel_pos[1] == pytest.approx(0.4 / radius, rel=1e-3)     # RF: address 100


def test_radius_multipliers_scale_each_sides_travel_not_the_wheel_angle() -> None:
    geo = GEO._replace(left_radius_multiplier=1.01, right_radius_multiplier=0.99)
    odo = Odometry(geo)
    last = drive(odo, straight(0.5, 20.0, 20), [i / 20.0 for i in range(21)])[-1]
    assert last.x == pytest.approx(0.5, rel=1e-3)              # the mean of 1.01 and 0.99
    assert last.theta == pytest.approx((0.99 - 1.01) * 0.5 / geo.track, rel=1e-3)
    assert last.wheel_pos[0] == pytest.approx(last.wheel_pos[1])  # both turned alike


def test_each_frames_side_travel_is_kept_with_the_radius_multipliers() -> None:
    """What calibrate's squares and noise runs replay: the step the pose took."""
    odo = Odometry(GEO._replace(left_radius_multiplier=1.02, right_radius_multiplier=0.98))
    drive(odo, [counts_for(0.0, 0.0), counts_for(0.01, 0.02)], [0.0, 0.05])
    left, right = odo.step
    assert left == pytest.approx(0.01 * 1.02, abs=2 * MM)
    assert right == pytest.approx(0.02 * 0.98, abs=2 * MM)


def test_a_reset_asked_from_another_thread_takes_effect_at_the_next_frame() -> None:
    odo = Odometry(GEO)
    drive(odo, straight(0.5, 20.0, 10), [i / 20.0 for i in range(11)])   # to 0.25 m
    assert odo.x == pytest.approx(0.25, abs=2 * MM)
    odo.request_reset()
    assert odo.x > 0.2                                   # not in the middle of a frame
    state = odo.update(counts_for(0.28, 0.28), 0.55)     # from zero: this frame's travel
    assert state is not None and state.x == pytest.approx(0.03, abs=2 * MM)
    assert state.cov.xx < 1e-6                           # the covariance began again too
