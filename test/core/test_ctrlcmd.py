"""Reading the vendor's /CtrlCmd addressing: sides, the four-driver form, strays."""
from __future__ import annotations

from mctrl_node.core.ctrlcmd import SideRequest, read_entries


def test_two_sides() -> None:
    assert read_entries([(100, 50), (101, -50)]) == SideRequest(50, -50)


def test_the_vendors_four_driver_form_is_accepted_silently() -> None:
    req = read_entries([(100, 300), (102, 300), (101, 200), (103, 200)])
    assert req == SideRequest(300, 200) and req.is_command


def test_a_rear_value_that_differs_is_reported_and_the_front_drives() -> None:
    req = read_entries([(100, 300), (102, 250), (101, 200), (103, 200)])
    assert (req.left, req.right, req.mismatched, req.unknown) == (300, 200, (102,), ())


def test_rear_only_is_no_command() -> None:
    req = read_entries([(102, 300), (103, 300)])
    assert not req.is_command and req.mismatched == () and req.unknown == ()


def test_unknown_addresses_are_reported_once_each_in_order() -> None:
    req = read_entries([(7, 1), (100, 5), (104, 1), (7, 2)])
    assert (req.left, req.right, req.unknown) == (5, None, (7, 104))
    assert not read_entries([]).is_command


def test_the_last_entry_of_an_address_wins() -> None:
    assert read_entries([(100, 1), (100, 2), (102, 2)]) == SideRequest(2, None)
