"""Facts of the FourDriver chassis and its controller, each stated once.

No ROS here. Sources and reasoning: ``docs/protocol.md`` sections 4 and 6 and
``docs/vendor-interface.md``. The node's parameters, the kinematics and the emulator all
take their defaults from here.
"""
from __future__ import annotations

from typing import Tuple

#: The four wheels in the order of the feedback frame's encoders.
WHEELS: Tuple[str, str, str, str] = ("LF", "RF", "LB", "RB")
#: The vendor's device address of each wheel, in ``WHEELS`` order.
WHEEL_ADDRS: Tuple[int, int, int, int] = (100, 101, 102, 103)
ADDR_LF, ADDR_RF, ADDR_LB, ADDR_RB = WHEEL_ADDRS
#: The two sides, in the order every (left, right) pair has.
SIDE_NAMES: Tuple[str, str] = ("left", "right")
#: Each wheel's side (0 left, 1 right), in ``WHEELS`` order.
SIDE_OF: Tuple[int, ...] = tuple(0 if name.startswith("L") else 1 for name in WHEELS)
#: Each side's wheels (indices into ``WHEELS``), front first.
WHEELS_OF: Tuple[Tuple[int, ...], ...] = tuple(
    tuple(i for i, side in enumerate(SIDE_OF) if side == s) for s in range(2))
#: In a command, the front wheel's address stands for its whole side.
ADDR_LEFT = ADDR_LF
ADDR_RIGHT = ADDR_RF

WHEEL_DIAMETER = 0.26         # m
GEAR_RATIO = 16.0             # motor turns per wheel turn (16:1; 20:1 exists too)
WHEEL_SEPARATION = 0.5        # m; not in the manual: a placeholder to measure
WHEEL_SEPARATION_MULTIPLIER = 1.0
MM_PER_COUNT = 1.0            # wheel travel per encoder count
# The manual's drawing of the dimensions is lost: these are placeholders to measure. The
# body must hold the 220 x 155 x 80 mm battery the manual names.
WHEELBASE = 0.5               # m, front axle to rear axle
WHEEL_WIDTH = 0.08            # m
BODY_LENGTH = 0.7             # m
BODY_WIDTH = 0.4              # m, between the wheels
BODY_HEIGHT = 0.2             # m, from the axles up

#: The controller stops the chassis after this long without a valid control frame, s.
CONTROLLER_WATCHDOG = 0.5
#: Keepalive the manual recommends (every 50..200 ms), frames per second.
KEEPALIVE_RATE = 10.0
