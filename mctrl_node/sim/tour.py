"""``mctrl-tour``: drives the chassis round a 2 m square over cmd_vel, again and again.

For looking at the robot (``view.launch``, ``make view``): the emulated chassis drives a
closed tour that stays in view. No ROS here: ``step`` says what to command at a time;
``mctrl_node.ros_io.tour`` and ``mctrl_node.ros2_io.tour`` publish it. Speeds stay inside the
node's default cmd_vel limits, so what RViz shows is what was asked.
"""
from __future__ import annotations

import math
from typing import List, Optional, Tuple

SIDE = 2.0          # m
SPEED = 0.5         # m/s
TURN_RATE = 1.0     # rad/s
PAUSE = 0.5         # s, standing still between a side and a turn
PERIOD = 0.1        # s between commands (10 Hz, as `rostopic pub -r 10`)
USAGE = ("usage: {} MCtrlNode mctrl-tour [ROS arguments]: drives the chassis round a {:.0f} m "
         "square over cmd_vel, from when the node subscribes, until Ctrl-C")
HELP = ("-h", "--help")

#: (seconds, linear m/s, angular rad/s); one lap. The ramps (1 m/s^2) shorten each side
#: by a few centimetres; the tour closes well enough to stay in view.
LAP: List[Tuple[float, float, float]] = [
    (SIDE / SPEED, SPEED, 0.0), (PAUSE, 0.0, 0.0),
    (math.pi / 2.0 / TURN_RATE, 0.0, TURN_RATE), (PAUSE, 0.0, 0.0),
] * 4
LAP_SECONDS = sum(seconds for seconds, _, _ in LAP)


def wants_help(argv: List[str]) -> bool:
    return any(a in HELP for a in argv[1:])


class Clock:
    """The tour's time, from the first moment a subscriber is there: a tour that started
    while discovery was still under way would turn before it had driven a side."""

    def __init__(self) -> None:
        self._start: Optional[float] = None

    def elapsed(self, now: float, subscribed: bool) -> Optional[float]:
        """Seconds into the tour, or None while nobody has subscribed yet."""
        if self._start is None:
            if not subscribed:
                return None
            self._start = now
        return now - self._start


def step(t: float) -> Tuple[float, float]:
    """(linear, angular) to command ``t`` seconds after the tour began."""
    t = t % LAP_SECONDS
    for seconds, v, w in LAP:
        if t < seconds:
            return v, w
        t -= seconds
    return 0.0, 0.0
