"""The tour mctrl-tour drives: a closed square inside the node's default limits."""
from __future__ import annotations

import math

from mctrl_node.core.settings import Settings
from mctrl_node.sim import tour


def test_one_lap_is_a_closed_square_within_the_default_limits() -> None:
    s = Settings()
    x = y = th = 0.0
    far = 0.0
    dt = 0.001
    t = 0.0
    while t < tour.LAP_SECONDS:
        v, w = tour.step(t)
        assert abs(v) <= s.max_linear_velocity and abs(w) <= s.max_angular_velocity
        x += v * math.cos(th) * dt
        y += v * math.sin(th) * dt
        th += w * dt
        far = max(far, math.hypot(x, y))
        t += dt
    assert math.hypot(x, y) < 0.02 and abs(math.remainder(th, 2 * math.pi)) < 0.01
    assert far > tour.SIDE                        # it went round, not nowhere
    assert tour.step(tour.LAP_SECONDS + 0.1) == tour.step(0.1)   # and goes round again
