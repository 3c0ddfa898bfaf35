"""The settings table of ``core.settings`` as ROS 2 parameters: declared with a
descriptor each (description with the unit, type, range, read-only where a change
needs a restart), checked by the table's own checks, and the safe ones live."""
from __future__ import annotations

import dataclasses
import sys
from typing import Any, Callable, Dict, List, Optional

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node

from ..common.parameters import ros2_only
from ..core import protocol, settings
from ..core.settings import LIVE, Settings, UsageError

BIG = sys.float_info.max
#: Ranges a descriptor can state, by the table's check.
RANGES: Dict[Callable[..., Any], Any] = {
    settings.non_negative: FloatingPointRange(from_value=0.0, to_value=BIG),
    settings.positive: FloatingPointRange(from_value=0.0, to_value=BIG),
    settings.percentage: FloatingPointRange(from_value=0.0, to_value=100.0),
    settings.rpm_limit: IntegerRange(from_value=1, to_value=protocol.RPM_MAX),
    settings.direction: IntegerRange(from_value=-1, to_value=1),
}


def type_of(default: Any) -> int:
    if isinstance(default, bool):
        return ParameterType.PARAMETER_BOOL
    if isinstance(default, int):
        return ParameterType.PARAMETER_INTEGER
    if isinstance(default, float):
        return ParameterType.PARAMETER_DOUBLE
    if isinstance(default, str):
        return ParameterType.PARAMETER_STRING
    first = default[0]
    if isinstance(first, int):
        return ParameterType.PARAMETER_INTEGER_ARRAY
    if isinstance(first, float):
        return ParameterType.PARAMETER_DOUBLE_ARRAY
    return ParameterType.PARAMETER_STRING_ARRAY


def descriptor(name: str, default: Any, unit: str, doc: str,
               check: Optional[Callable[..., Any]] = None) -> ParameterDescriptor:
    d = ParameterDescriptor(name=name, type=type_of(default), read_only=name not in LIVE,
                            description=doc + (" [{}]".format(unit) if unit else ""))
    limits = RANGES.get(check) if check is not None else None
    if isinstance(limits, FloatingPointRange) and d.type == ParameterType.PARAMETER_DOUBLE:
        d.floating_point_range = [limits]
    elif isinstance(limits, IntegerRange) and d.type == ParameterType.PARAMETER_INTEGER:
        d.integer_range = [limits]
    if name not in LIVE:
        d.additional_constraints = "read-only: restart the node to change it"
    return d


def plain(value: Any) -> Any:
    """A parameter value as the table's checks take it (lists, not array.array)."""
    return list(value) if hasattr(value, "tolist") or isinstance(value, tuple) else value


def declare(node: Node) -> Dict[str, Any]:
    """Declare every parameter; their values by name. UsageError for a value of the
    wrong type, with what to write instead."""
    checks = {f.name: f.metadata["check"] for f in dataclasses.fields(Settings)}
    values: Dict[str, Any] = {}
    for name, default, unit, doc in settings.describe() + ros2_only():
        default = list(default) if isinstance(default, tuple) else default
        try:
            p = node.declare_parameter(name, default, descriptor(name, default, unit, doc,
                                                                 checks.get(name)))
        except InvalidParameterTypeException as err:
            raise UsageError("parameter {} must be of type {} (like its default {!r}): {}"
                             .format(name, type(default).__name__, default, err)) from None
        except ParameterException as err:
            raise UsageError("parameter {}: {}".format(name, err)) from None
        values[name] = plain(p.value)
    return values


def values(node: Node) -> Dict[str, Any]:
    """Every declared parameter's value now (a managed node reads them on configure)."""
    return {name: plain(node.get_parameter(name).value)
            for name, *_ in settings.describe() + ros2_only() if node.has_parameter(name)}


class LiveParameters:
    """Checks a ``ros2 param set`` of the live parameters and hands the new settings to
    ``apply``; a bad value is refused with the check's reason."""

    def __init__(self, node: Node, current: Callable[[], Settings],
                 apply: Callable[[Settings], None]) -> None:
        self._current = current
        self._apply = apply
        self._node = node
        node.add_on_set_parameters_callback(self._on_set)

    def close(self) -> None:
        """No more changes handed on (a managed node's cleanup)."""
        self._node.remove_on_set_parameters_callback(self._on_set)

    def _on_set(self, params: List[Any]) -> SetParametersResult:
        changes = {p.name: plain(p.value) for p in params if p.name in LIVE}
        if not changes:
            return SetParametersResult(successful=True)
        values = dataclasses.asdict(self._current())
        values.update(changes)
        try:
            new = settings.make_settings(values, {})
        except UsageError as err:
            return SetParametersResult(successful=False, reason=str(err))
        self._apply(new)
        return SetParametersResult(successful=True)
