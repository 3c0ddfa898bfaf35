"""The chassis' health, judged in one place: whether feedback is fresh, and what the
latest frame says holds the chassis (which bumpers are pressed, with their switches).
The node's diagnostics, its motion state and its diagnostics schedule, and the field
tools' status line and panel all ask here. Which wheels lost their motor driver is the
frame's own (``protocol.Feedback.lost_wheels``). No ROS.
"""
from __future__ import annotations

from typing import Optional, Tuple

from . import protocol


def fresh(heard: Optional[float], now: float, timeout: float) -> bool:
    """Feedback heard at ``heard`` (None: never) is still current at ``now``."""
    return heard is not None and now - heard <= timeout


def stale_at(heard: Optional[float], timeout: float) -> float:
    """When feedback heard at ``heard`` stops being fresh (inf: never heard)."""
    return float("inf") if heard is None else heard + timeout


def pressed(fb: Optional[protocol.Feedback],
            enabled: Tuple[bool, bool] = (True, True)) -> Tuple[bool, bool]:
    """(front, rear): pressed in the frame and enabled by its switch, so the controller
    stops that way."""
    if fb is None:
        return False, False
    return fb.front_bumper and enabled[0], fb.rear_bumper and enabled[1]
