"""Dead reckoning from the four wheel encoders of each feedback frame.

No ROS here; the node turns ``OdomState`` into nav_msgs/Odometry, TF and joint states.
"""
from __future__ import annotations

from collections import deque
from typing import Deque, List, NamedTuple, Optional, Sequence, Tuple

from . import protocol
from .covariance import NO_ERRORS, ZERO, Block, ErrorModel, propagated, twist_variances
from .kinematics import Geometry, midpoint_step, side_travel, wrap

#: How late the reader may be: frames that queued meanwhile arrive together, 0 s apart,
#: so each frame's travel is judged against this much more time than its arrival gap.
READ_LATENESS = 0.25    # s
#: Velocities are the travel over the last frames spanning at least this long (frames
#: read together are 0 s apart; one arrival gap alone would give spikes).
VELOCITY_WINDOW = 0.1   # s
#: The encoder field (LF RF LB RB of the frame) of each physical wheel, as wired and
#: with the sides swapped (address 100's wheels on the right).
STRAIGHT = (0, 1, 2, 3)
SWAPPED = (1, 0, 3, 2)


class OdomState(NamedTuple):
    x: float
    y: float
    theta: float
    v: float            # m/s, base frame
    w: float            # rad/s
    wheel_pos: Tuple[float, float, float, float]   # rad, LF RF LB RB
    wheel_vel: Tuple[float, float, float, float]   # rad/s
    cov: Block = ZERO   # the pose's x/y/yaw covariance
    var_v: float = 0.0  # (m/s)^2
    var_w: float = 0.0  # (rad/s)^2


class _Sample(NamedTuple):
    t: float
    travel: float                  # m, signed, since the start
    heading: float                 # rad, not wrapped
    wheel_pos: Tuple[float, ...]
    left: float                    # m each side travelled, each step's size summed
    right: float
    turned: float                  # rad, each step's size summed


class Odometry:
    """Dead reckoning from the four encoder counts of each feedback frame.

    A count's delta is the difference modulo 2^32 read as int32, so the wrap changes
    nothing. Each side's travel is the mean of its front and back wheel times its radius
    multiplier; the direction arguments are applied (to the wheels of their address), so
    forward is forward, and with ``swap_sides`` the wheels of address 100 are the right
    side's (wheel positions and velocities are in the physical LF RF LB RB order). A
    delta implying more than twice the possible wheel speed (over its arrival gap plus
    ``READ_LATENESS``) is dropped and counted, not integrated. Velocities are taken over
    ``VELOCITY_WINDOW``; ``wheel_rate`` is each wheel's over the last frame alone (the
    stall rule's: it must not wait for a window to notice a wheel that stopped). The
    pose's covariance is propagated from ``model`` (``covariance``), the twist's taken
    over the velocity window.
    """

    def __init__(self, geometry: Geometry, *, left_dir: int = 1, right_dir: int = 1,
                 max_rpm: float = protocol.RPM_MAX, swap_sides: bool = False,
                 model: ErrorModel = NO_ERRORS) -> None:
        self.geo = geometry
        self.model = model
        self.dirs = (left_dir, right_dir, left_dir, right_dir)
        #: The encoder field of each physical wheel, LF RF LB RB.
        self.fields = SWAPPED if swap_sides else STRAIGHT
        self.max_wheel_speed = geometry.wheel_speed(max_rpm)
        self.dropped = 0
        # what each frame needs of the geometry, worked out once (it runs per frame)
        self._m = geometry.mm_per_count / 1000.0                  # m per count
        self._scale = tuple(self._m * s for s in self.dirs)       # m per count, signed
        self._track = geometry.track
        self._radius = geometry.wheel_diameter / 2.0
        self._count = self._m * max(geometry.left_radius_multiplier,
                                    geometry.right_radius_multiplier)
        self._last: Optional[Sequence[int]] = None
        self._last_t = 0.0
        self._travel = self._heading = 0.0
        self._left = self._right = self._turned = 0.0
        self._window: Deque[_Sample] = deque()
        self._reset_asked = False
        self.reset()

    def reset(self) -> None:
        """Pose back to zero (wheel positions too); the next frame is the new origin."""
        self.x = self.y = self.theta = 0.0
        #: The last frame's side travel (left, right, m, radius multipliers applied).
        self.step: Tuple[float, float] = (0.0, 0.0)
        self.v = self.w = 0.0
        self.wheel_pos: Tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self.wheel_vel: Tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self.wheel_rate: List[float] = [0.0, 0.0, 0.0, 0.0]
        self.cov = ZERO
        self.var_v = self.var_w = 0.0
        self._window.clear()

    def request_reset(self) -> None:
        """``reset`` at the next frame, from any thread (a service's): the frame's own
        thread applies it, so no frame is integrated half before and half after."""
        self._reset_asked = True

    def update(self, counts: Sequence[int], t: float) -> Optional[OdomState]:
        """Integrate one frame's counts read at monotonic time ``t``; None for the first
        frame or a dropped one."""
        if self._reset_asked:
            self._reset_asked = False
            self.reset()
        last, self._last = self._last, counts
        last_t, self._last_t = self._last_t, t
        if last is None:
            return None
        raw = [d * k for d, k in zip(protocol.encoder_deltas(counts, last), self._scale)]
        limit = 2.0 * self.max_wheel_speed * (max(t - last_t, 0.0) + READ_LATENESS) + \
            2.0 * self._m
        if max(raw) > limit or min(raw) < -limit:
            self.dropped += 1
            return None
        d = raw if self.fields is STRAIGHT else [raw[i] for i in self.fields]
        self.step = dl, dr = side_travel(d, self.geo)
        track = self._track
        self.x, self.y, theta, ds, dth, mid = midpoint_step(self.x, self.y, self.theta,
                                                            dl, dr, track)
        self.theta = wrap(theta)
        if dl or dr:                    # standing: nothing grows
            self.cov = propagated(self.cov, ds, dth, mid, dl, dr, track, self.model)
        self._travel += ds
        self._heading += dth
        self._left += abs(dl)
        self._right += abs(dr)
        self._turned += abs(dth)
        radius = self._radius
        turned = [x / radius for x in d]              # rad, each wheel
        self.wheel_pos = tuple([p + a for p, a in zip(self.wheel_pos, turned)])
        gap = t - last_t
        if gap > 0.0:
            self.wheel_rate = [a / gap for a in turned]
        self._velocities(t)
        return self.state()

    def _velocities(self, t: float) -> None:
        """Body and wheel velocities over the window that ends with this frame."""
        window = self._window
        pos = self.wheel_pos
        window.append(_Sample(t, self._travel, self._heading, pos,
                              self._left, self._right, self._turned))
        while len(window) > 1 and window[1].t <= t - VELOCITY_WINDOW:
            window.popleft()            # the oldest left is the newest a window ago
        base = window[0]
        span = t - base.t
        if span <= 0.0:
            return                      # read together with the first: nothing to go on
        self.v = (self._travel - base.travel) / span
        self.w = (self._heading - base.heading) / span
        self.var_v, self.var_w = twist_variances(
            span, self._left - base.left, self._right - base.right,
            self._turned - base.turned, self._track, self._count, self.model)
        self.wheel_vel = tuple([(a - b) / span for a, b in zip(pos, base.wheel_pos)])

    def state(self) -> OdomState:
        return OdomState(self.x, self.y, self.theta, self.v, self.w,
                         self.wheel_pos, self.wheel_vel,  # type: ignore[arg-type]
                         self.cov, self.var_v, self.var_w)
