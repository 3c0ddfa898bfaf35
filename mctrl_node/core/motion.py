"""Why the chassis will not move: the reason keys, most fundamental first.

No ROS. The same keys name why a command is not obeyed (``command.Drive`` refuses it),
what the node's ``motion_state`` topic lists, and what the field tools show. ``Gate``
decides whether a command is obeyed; ``assess`` says, from what the driver knows, every
reason the chassis will not move and what to do.
"""
from __future__ import annotations

from typing import Dict, NamedTuple, Optional, Tuple

from . import health, protocol

#: A fault of the node's own came back (``faults``): it stops the chassis and exits.
INTERNAL_FAULT = "internal_fault"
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
REASONS = (INTERNAL_FAULT, NO_LINK, NO_FEEDBACK, INACTIVE, MOTORS_DISABLED, RC_OVERRIDE,
           DRIVER_FAULT, STALLED, BUMPER_FRONT, BUMPER_REAR)
#: What ``Gate.refusal`` may answer, in its order.
REFUSALS = (INTERNAL_FAULT, INACTIVE, MOTORS_DISABLED, STALLED)
#: The reasons that are faults (diagnostics ERROR); the others are a switch or a state.
FAULTS = (INTERNAL_FAULT, NO_LINK, NO_FEEDBACK, DRIVER_FAULT, STALLED)
#: A command refused for what it is, not for the chassis' state: NaN or infinite.
NOT_FINITE = "not_finite"


class Gate:
    """Whether a command is obeyed now, and why not: the one place that decides. Set by
    the drive's owner (a managed node's state, the motors switch, the stall rule)."""

    def __init__(self) -> None:
        self.held = False
        self.enabled = True
        self.stalled = False
        #: The lasting internal fault's line ("" while none): nothing is obeyed again.
        self.fault = ""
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
        if self.fault:
            return INTERNAL_FAULT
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


class Voice(NamedTuple):
    """How one program words what differs in it: its private names (``~``, ``~/``),
    the way to activate a managed node, and the way back from a stall."""

    private: str = "~"
    activate: str = "activate it"
    unstall: str = "send a zero command or call {private}clear_fault"

    def fill(self, text: str, **particulars: str) -> str:
        return text.format(activate=self.activate,
                           unstall=self.unstall.format(private=self.private),
                           private=self.private, **particulars)


#: The ROS 1 node's words, and everybody's where nothing differs.
DEFAULT_VOICE = Voice()


class Words(NamedTuple):
    """A reason in words: ``detail`` what holds the chassis and what to do (the motion
    state's line), ``refused`` what a command refused for it hears, after its topic's
    name. ``{private}``, ``{activate}``, ``{unstall}`` are the ``Voice``'s; ``{port}``,
    ``{wheels}``, ``{stall}`` the particulars."""

    detail: str
    refused: str = ""


#: Every reason's words: the one table, for the motion state and for refused commands.
WORDS: Dict[str, Words] = {
    INTERNAL_FAULT: Words("internal fault in {fault}: the chassis is stopped and the node "
                          "exits (respawn starts it again; the log has the traceback)",
                          " ignored: the node has an internal fault and is exiting"),
    NO_LINK: Words("serial port {port} is not open: check the cable and that the controller "
                   "is powered (the port is opened again by itself)"),
    NO_FEEDBACK: Words("the controller on {port} sends no feedback: check its power, the baud "
                       "rate and the TX/RX wiring"),
    INACTIVE: Words("the node is inactive, its motors braked: {activate}",
                    " not obeyed: the node is inactive, its motors braked ({activate})"),
    MOTORS_DISABLED: Words("the motors are disabled (coasting): call {private}"
                           "set_motors_enabled true",
                           " ignored: motors are disabled (call {private}set_motors_enabled "
                           "true)"),
    RC_OVERRIDE: Words("the RC transmitter has control of the chassis: switch it off to "
                       "hand control back"),
    DRIVER_FAULT: Words("motor driver(s) {wheels} lost communication with the controller: "
                        "check their cables and power"),
    STALLED: Words("stalled: {stall}; both sides stopped: free the wheel, then {unstall}",
                   " ignored: the chassis is stalled, both sides stopped ({unstall})"),
    BUMPER_FRONT: Words("the front bumper is pressed: clear the obstacle (front_bumper false "
                        "ignores it)"),
    BUMPER_REAR: Words("the rear bumper is pressed: clear the obstacle (rear_bumper false "
                       "ignores it)"),
    # Finite wheel velocities may still make an infinite body velocity (1e308 rad/s).
    NOT_FINITE: Words("", " rejected: the command is not a finite velocity"),
}
CAN_MOVE = "can move: commands are obeyed"


class Inputs(NamedTuple):
    """What the driver knows at a moment, for ``assess``."""

    linked: bool                     # the port is open
    heard: bool                      # feedback is fresh (``health.fresh``)
    gate: Gate
    rc_active: bool = False          # from the latest feedback frame
    lost_wheels: Tuple[str, ...] = ()
    front_pressed: bool = False      # pressed and enabled (``health.pressed``)
    rear_pressed: bool = False
    stall: str = ""                  # the stall's sentence


def assess(i: Inputs, voice: Voice = DEFAULT_VOICE, port: str = "") -> MotionState:
    """Every reason the chassis will not move now, most fundamental first, and one line
    for the first, in ``voice``. Without the link or fresh feedback, what the last frame
    said is not current, so it is left out."""
    reasons = []
    if i.gate.fault:
        reasons.append(INTERNAL_FAULT)
    if not i.linked:
        reasons.append(NO_LINK)
    elif not i.heard:
        reasons.append(NO_FEEDBACK)
    if i.gate.held:
        reasons.append(INACTIVE)
    if not i.gate.enabled:
        reasons.append(MOTORS_DISABLED)
    current = i.linked and i.heard
    lost = i.lost_wheels if current else ()
    for key, holds in ((RC_OVERRIDE, current and i.rc_active), (DRIVER_FAULT, bool(lost)),
                       (STALLED, i.gate.stalled), (BUMPER_FRONT, current and i.front_pressed),
                       (BUMPER_REAR, current and i.rear_pressed)):
        if holds:
            reasons.append(key)
    if not reasons:
        return MotionState(True, (), CAN_MOVE)
    detail = words(reasons[0], voice, port=port, wheels=", ".join(lost),
                   stall=i.stall or "a wheel did not turn", fault=i.gate.fault)
    if len(reasons) > 1:
        detail += " (also: {})".format(", ".join(reasons[1:]))
    return MotionState(False, tuple(reasons), detail)


def words(reason: str, voice: Voice = DEFAULT_VOICE, **particulars: str) -> str:
    """``reason``'s line from ``WORDS``, in ``voice``, with its particulars: what every
    log line, status and state that names a reason says."""
    return voice.fill(WORDS[reason].detail, **particulars)


def refused(voice: Voice) -> Dict[str, str]:
    """What a refused command hears, by reason, after its topic's name."""
    return {key: voice.fill(w.refused) for key, w in WORDS.items() if w.refused}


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
    front, rear = health.pressed(fb, bumpers)
    return Inputs(linked=linked, heard=heard, gate=gate or Gate(),
                  rc_active=bool(fb and fb.rc_active),
                  lost_wheels=fb.lost_wheels if fb else (), front_pressed=front,
                  rear_pressed=rear, stall=stall)
