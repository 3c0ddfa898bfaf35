"""What a vendor /CtrlCmd message asks for, read without ROS.

The controller drives sides, not wheels: address 100 (left front) stands for the left
side and 101 (right front) for the right side. The vendor's own commander also sends
102 (left back) and 103 (right back) with the same speeds as their side's front; those
are accepted silently. A rear value that differs from its front, or an address outside
100..103, is reported so the node can warn. See docs/vendor-interface.md.
"""
from __future__ import annotations

from typing import Dict, Iterable, NamedTuple, Optional, Tuple

from .chassis import ADDR_LB, ADDR_LEFT, ADDR_RB, ADDR_RIGHT

#: Each back wheel's address, and the front address that stands for its side.
REAR_OF_SIDE = {ADDR_LB: ADDR_LEFT, ADDR_RB: ADDR_RIGHT}


class SideRequest(NamedTuple):
    """Per-side motor RPM a message asks for (None: that side is not named)."""

    left: Optional[int]
    right: Optional[int]
    #: Addresses outside 100..103, in message order (duplicates dropped).
    unknown: Tuple[int, ...] = ()
    #: Back-wheel addresses whose VRPM differs from their side's front.
    mismatched: Tuple[int, ...] = ()

    @property
    def is_command(self) -> bool:
        """A message naming neither side (only 102/103, or nothing known) is no command."""
        return self.left is not None or self.right is not None


def read_entries(entries: Iterable[Tuple[int, int]]) -> SideRequest:
    """Read (address, VRPM) pairs; for several entries of one address the last wins."""
    front: Dict[int, int] = {}
    rear: Dict[int, int] = {}
    unknown: Dict[int, None] = {}
    for addr, rpm in entries:
        if addr in (ADDR_LEFT, ADDR_RIGHT):
            front[addr] = rpm
        elif addr in REAR_OF_SIDE:
            rear[addr] = rpm
        else:
            unknown[addr] = None
    mismatched = tuple(addr for addr, rpm in sorted(rear.items())
                       if REAR_OF_SIDE[addr] in front and front[REAR_OF_SIDE[addr]] != rpm)
    return SideRequest(front.get(ADDR_LEFT), front.get(ADDR_RIGHT), tuple(unknown), mismatched)
