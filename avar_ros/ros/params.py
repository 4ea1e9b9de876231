"""Declared, described and validated ROS parameters for the nodes."""
from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Sequence

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult


@dataclass(frozen=True)
class Param:
    """One node parameter: default, description, and a check that returns a reason when invalid."""

    name: str
    default: Any
    description: str
    check: Optional[Callable[[Any], Optional[str]]] = None
    read_only: bool = False


def at_least(minimum) -> Callable[[Any], Optional[str]]:
    """Return a check that answers a reason when a value is below `minimum`."""
    return lambda v: None if v >= minimum else f'must be >= {minimum}'


def greater_than(minimum) -> Callable[[Any], Optional[str]]:
    """Return a check that answers a reason when a value is not above `minimum`."""
    return lambda v: None if v > minimum else f'must be > {minimum}'


def one_of(choices: Sequence[str]) -> Callable[[Any], Optional[str]]:
    """Return a check that answers a reason when a value is not one of `choices`."""
    return lambda v: None if v in choices else f'must be one of {list(choices)}'


def in_range(low, high) -> Callable[[Any], Optional[str]]:
    """Return a check that answers a reason when a value lies outside [low, high]."""
    return lambda v: None if low <= v <= high else f'must lie in [{low}, {high}]'


class NodeParameters:
    """Declares `specs` on `node`; invalid values are logged, counted and replaced or refused.

    At start-up an invalid value is logged with its reason and the default is used instead, so the
    node keeps running; at run time an invalid `ros2 param set` is refused with the reason.
    `values` always holds the values in force.
    """

    def __init__(self, node, specs: Sequence[Param],
                 on_change: Optional[Callable[[Dict[str, Any]], None]] = None):
        """Declare every parameter and validate the values given at start-up."""
        self._node = node
        self._specs = {p.name: p for p in specs}
        self._on_change = on_change
        self.invalid_count = 0
        self.values: Dict[str, Any] = {}
        for spec in specs:
            param = node.declare_parameter(spec.name, spec.default, ParameterDescriptor(
                description=spec.description, read_only=spec.read_only, dynamic_typing=True))
            value = param.value
            reason = self._reason(spec, value)
            if reason:
                self.invalid_count += 1
                node.get_logger().error(
                    f'invalid parameter {spec.name}={value!r}: {reason}; '
                    f'using the default {spec.default!r}')
                value = spec.default
            self.values[spec.name] = self._coerce(spec, value)
        node.add_on_set_parameters_callback(self._set_callback)

    def __getitem__(self, name: str):
        """Return the value in force of parameter `name`."""
        return self.values[name]

    @staticmethod
    def _reason(spec: Param, value) -> Optional[str]:
        if type(value) is not type(spec.default) and not (
                isinstance(spec.default, float) and isinstance(value, int)):
            return f'must be of type {type(spec.default).__name__}'
        return spec.check(value) if spec.check else None

    @staticmethod
    def _coerce(spec: Param, value):
        return float(value) if isinstance(spec.default, float) else value

    def _set_callback(self, parameters) -> SetParametersResult:
        changed = {}
        for p in parameters:
            spec = self._specs.get(p.name)
            if spec is None:
                continue
            reason = self._reason(spec, p.value)
            if reason:
                self.invalid_count += 1
                message = f'invalid parameter {p.name}={p.value!r}: {reason}'
                self._node.get_logger().error(message)
                return SetParametersResult(successful=False, reason=message)
            changed[p.name] = self._coerce(spec, p.value)
        self.values.update(changed)
        if changed and self._on_change:
            self._on_change(changed)
        return SetParametersResult(successful=True)
