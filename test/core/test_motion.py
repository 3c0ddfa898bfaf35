"""Why the chassis will not move: the gate that refuses commands, and the reasons."""
from __future__ import annotations

from typing import Any, Dict

from mctrl_node.core import motion


def test_the_gate_refuses_with_the_first_reason_and_a_zero_command_ends_a_stall() -> None:
    g = motion.Gate()
    assert g.refusal() is None and g.command(False, 1.0) is None
    g.stalled = True
    assert g.command(False, 2.0) == motion.STALLED and g.stalled
    assert g.command(True, 2.1) is None and not g.stalled
    g.stalled, g.enabled = True, False
    assert g.command(False, 3.0) == motion.MOTORS_DISABLED
    g.held = True
    assert g.refusal() == motion.INACTIVE
    assert not g.quiet(3.2, 0.5) and g.quiet(3.5, 0.5) and not g.quiet(9.0, 0.0)


def assess(**kw: Any) -> motion.MotionState:
    fields: Dict[str, Any] = dict(linked=True, heard=True, gate=motion.Gate())
    fields.update(kw)
    return motion.assess(motion.Inputs(**fields), motion.DEFAULT_VOICE, "/dev/ttyUSB0")


def test_an_idle_node_can_move_with_no_reasons() -> None:
    assert assess() == motion.MotionState(True, (), motion.CAN_MOVE)


def test_every_reason_in_order_and_the_detail_of_the_first() -> None:
    g = motion.Gate()
    g.held, g.enabled, g.stalled = True, False, True
    st = assess(gate=g, rc_active=True, lost_wheels=("RF", "RB"),
                front_pressed=True, rear_pressed=True, stall="the left side ...")
    assert st.reasons == motion.REASONS[3:] and not st.can_move
    assert st.detail.startswith("the node is inactive") and "also: motors_disabled" in st.detail
    only = assess(lost_wheels=("RF", "RB"))
    assert only.reasons == (motion.DRIVER_FAULT,) and "RF, RB" in only.detail
    stalled = motion.Gate()
    stalled.stalled = True
    assert "~clear_fault" in assess(gate=stalled, stall="the left side x").detail


def test_an_internal_fault_comes_before_every_other_reason_and_refuses_all() -> None:
    g = motion.Gate()
    g.held, g.fault = True, "writer: IndexError: tuple index out of range"
    st = assess(linked=False, gate=g)
    assert st.reasons == (motion.INTERNAL_FAULT, motion.NO_LINK, motion.INACTIVE)
    assert st.detail.startswith("internal fault in writer: IndexError: tuple index out of "
                                "range: the chassis is stopped and the node exits")
    assert g.refusal() == motion.INTERNAL_FAULT and g.command(True, 1.0) == motion.INTERNAL_FAULT


def test_without_the_link_or_fresh_feedback_the_last_frame_is_not_believed() -> None:
    st = assess(linked=False, rc_active=True, front_pressed=True)
    assert st.reasons == (motion.NO_LINK,) and "/dev/ttyUSB0" in st.detail
    st = assess(heard=False, lost_wheels=("LF",))
    assert st.reasons == (motion.NO_FEEDBACK,)


def test_a_program_says_in_its_own_voice_only_what_differs_in_it() -> None:
    g = motion.Gate()
    g.held = True
    voice = motion.Voice(private="~/", activate="ros2 lifecycle set /x activate")
    st = motion.assess(motion.Inputs(True, True, g), voice)
    assert st.detail == "the node is inactive, its motors braked: ros2 lifecycle set /x activate"
    refused = motion.refused(voice)
    assert refused[motion.INACTIVE] == (" not obeyed: the node is inactive, its motors braked "
                                        "(ros2 lifecycle set /x activate)")
    assert "~/set_motors_enabled" in refused[motion.MOTORS_DISABLED]
    assert "~/clear_fault" in refused[motion.STALLED]
    g.held, g.stalled = False, True
    panel = motion.Voice(unstall="press space (stop)")
    st = motion.assess(motion.Inputs(True, True, g, stall="LB did not follow"), panel)
    assert st.detail == ("stalled: LB did not follow; both sides stopped: free the wheel, "
                         "then press space (stop)")


def test_every_reason_has_its_words_and_every_refusal_its_sentence() -> None:
    assert set(motion.WORDS) == set(motion.REASONS + (motion.NOT_FINITE,))
    assert all(motion.WORDS[r].detail for r in motion.REASONS)
    assert set(motion.refused(motion.DEFAULT_VOICE)) == set(motion.REFUSALS +
                                                            (motion.NOT_FINITE,))
