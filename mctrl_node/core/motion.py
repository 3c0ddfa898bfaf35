"""Why the chassis will not move: the reason keys, most fundamental first.

No ROS. The same keys name why a command is not obeyed (``command.Drive`` refuses it),
what the node's ``motion_state`` topic lists, and what the field tools show. ``Gate``
decides whether a command is obeyed; ``assess`` says, from what the driver knows, every
reason the chassis will not move and what to do.
"""
from __future__ import annotations

from typing import Dict, NamedTuple, Optional, Sequence, Tuple

from . import chassis, protocol

#: The port is missing or unplugged.
NO_LINK = "no_link"
#: The port is open but the controller sends no feedback.
NO_FEEDBACK = "no_feedback"
#: A managed node not active: braked stop frames, commands not obeyed.
INACTIVE = "inactive"
#: ~set_motors_enabled false: the motors coast, commands ignored.
MOTORS_DISABLED = "motors_disabled"
#: The RC transmitter has control of the chassis.
RC_OVERRIDE = "rc_override"
#: A motor driver lost communication with the controller.
DRIVER_FAULT = "driver_fault"
#: A side commanded to turn did not: stopped until the commands return to zero.
STALLED = "stalled"
#: An enabled bumper is pressed: the controller stops that way.
BUMPER_FRONT = "bumper_front"
BUMPER_REAR = "bumper_rear"
#: Every reason, in the order a list of them is given.
REASONS = (NO_LINK, NO_FEEDBACK, INACTIVE, MOTORS_DISABLED, RC_OVERRIDE, DRIVER_FAULT,
           STALLED, BUMPER_FRONT, BUMPER_REAR)
#: What ``Gate.refusal`` may answer, in its order.
REFUSALS = (INACTIVE, MOTORS_DISABLED, STALLED)
#: The reasons that are faults (diagnostics ERROR); the others are a switch or a state.
FAULTS = (NO_LINK, NO_FEEDBACK, DRIVER_FAULT, STALLED)
#: A command refused for what it is, not for the chassis' state: NaN or infinite.
NOT_FINITE = "not_finite"


class Gate:
    """Whether a command is obeyed now, and why not: the one place that decides. Set by
    the drive's owner (a managed node's state, the motors switch, the stall rule)."""

    def __init__(self) -> None:
        self.held = False
        self.enabled = True
        self.stalled = False
        #: When the last command arrived, obeyed or not.
        self.attempted: Optional[float] = None

    def command(self, zero: bool, stamp: float) -> Optional[str]:
        """A command arriving at ``stamp``: its refusal, None when obeyed. A zero command
        ends a stall (the commands have returned to zero)."""
        self.attempted = stamp
        if zero and self.stalled:
            self.stalled = False
        return self.refusal()

    def quiet(self, now: float, timeout: float) -> bool:
        """No command for ``timeout`` (> 0) seconds: the command timeout's end of a stall."""
        return timeout > 0 and (self.attempted is None or now - self.attempted >= timeout)

    def refusal(self) -> Optional[str]:
        """The first reason a command would not be obeyed, None when it would."""
        if self.held:
            return INACTIVE
        if not self.enabled:
            return MOTORS_DISABLED
        if self.stalled:
            return STALLED
        return None


class MotionState(NamedTuple):
    """What ``motion_state`` says: whether a command would move the chassis, every reason
    it would not (``REASONS`` order) and one line for a person."""

    can_move: bool
    reasons: Tuple[str, ...]
    detail: str


#: What each reason means and what to do; ``{private}`` is how the node writes its
#: private names, ``{port}`` the serial port, ``{wheels}`` and ``{stall}`` the particulars.
DETAILS: Dict[str, str] = {
    NO_LINK: "serial port {port} is not open: check the cable and that the controller is "
             "powered (the port is opened again by itself)",
    NO_FEEDBACK: "the controller on {port} sends no feedback: check its power, the baud "
                 "rate and the TX/RX wiring",
    INACTIVE: "the node is inactive, its motors braked: activate it",
    MOTORS_DISABLED: "the motors are disabled (coasting): call {private}set_motors_enabled "
                     "true",
    RC_OVERRIDE: "the RC transmitter has control of the chassis: switch it off to hand "
                 "control back",
    DRIVER_FAULT: "motor driver(s) {wheels} lost communication with the controller: check "
                  "their cables and power",
    STALLED: "stalled: {stall}; both sides stopped: free the wheel, then send a zero "
             "command or call {private}clear_fault",
    BUMPER_FRONT: "the front bumper is pressed: clear the obstacle (front_bumper false "
                  "ignores it)",
    BUMPER_REAR: "the rear bumper is pressed: clear the obstacle (rear_bumper false "
                 "ignores it)",
}
CAN_MOVE = "can move: commands are obeyed"


class Inputs(NamedTuple):
    """What the driver knows at a moment, for ``assess``."""

    linked: bool                     # the port is open
    heard: bool                      # feedback arrived within feedback_timeout
    gate: Gate
    rc_active: bool = False          # from the latest feedback frame
    driver_lost: Sequence[bool] = (False,) * 4
    front_pressed: bool = False      # pressed and enabled
    rear_pressed: bool = False
    stall: str = ""                  # the stall's sentence


def assess(i: Inputs, texts: Dict[str, str], private: str = "~",
           port: str = "") -> MotionState:
    """Every reason the chassis will not move now, most fundamental first, and one line
    for the first (``texts`` are the generation's own words for some reasons). Without
    the link or fresh feedback, what the last frame said is not current, so it is left
    out."""
    reasons = []
    if not i.linked:
        reasons.append(NO_LINK)
    elif not i.heard:
        reasons.append(NO_FEEDBACK)
    if i.gate.held:
        reasons.append(INACTIVE)
    if not i.gate.enabled:
        reasons.append(MOTORS_DISABLED)
    current = i.linked and i.heard
    lost = [w for w, down in zip(chassis.WHEELS, i.driver_lost) if down] if current else []
    for key, holds in ((RC_OVERRIDE, current and i.rc_active), (DRIVER_FAULT, bool(lost)),
                       (STALLED, i.gate.stalled), (BUMPER_FRONT, current and i.front_pressed),
                       (BUMPER_REAR, current and i.rear_pressed)):
        if holds:
            reasons.append(key)
    if not reasons:
        return MotionState(True, (), CAN_MOVE)
    words = dict(DETAILS, **texts)
    detail = words[reasons[0]].format(private=private, port=port, wheels=", ".join(lost),
                                      stall=i.stall or "a wheel did not turn")
    if len(reasons) > 1:
        detail += " (also: {})".format(", ".join(reasons[1:]))
    return MotionState(False, tuple(reasons), detail)


def line(state: MotionState) -> str:
    """The state as the field tools show it: ``can move``, or the reasons and the detail."""
    if state.can_move:
        return "can move"
    return "CANNOT MOVE ({}): {}".format(", ".join(state.reasons), state.detail)


def from_feedback(fb: Optional[protocol.Feedback], linked: bool, heard: bool,
                  gate: Optional[Gate] = None, stall: str = "",
                  bumpers: Tuple[bool, bool] = (True, True)) -> Inputs:
    """``Inputs`` from the latest feedback frame (None: none yet) and the link; a pressed
    bumper counts where ``bumpers`` (front, rear) enables it."""
    return Inputs(linked=linked, heard=heard, gate=gate or Gate(),
                  rc_active=bool(fb and fb.rc_active),
                  driver_lost=fb.driver_lost if fb else (False,) * 4,
                  front_pressed=bool(fb and fb.front_bumper and bumpers[0]),
                  rear_pressed=bool(fb and fb.rear_bumper and bumpers[1]), stall=stall)
