"""Declared, described and validated ROS parameters for the nodes."""
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Sequence, Tuple

from diagnostic_msgs.msg import DiagnosticStatus
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult

WARN = DiagnosticStatus.WARN
REFUSED_HOLD = 10.0  # s that /diagnostics stays at WARN after a refused parameter set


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
    node keeps running (and /diagnostics stays at WARN: the configuration is wrong). At run time
    the set callback only validates: an invalid `ros2 param set` is refused with the reason,
    counted, and raises /diagnostics to WARN for `REFUSED_HOLD` s. Accepted values take effect in
    rclpy's post-set callback, after rclpy has committed them: `values` is updated, then
    `on_change(changed)` runs. `values` always holds the values in force.
    """

    def __init__(self, node, specs: Sequence[Param],
                 on_change: Optional[Callable[[Dict[str, Any]], None]] = None):
        """Declare every parameter, validate the start-up values, register the callbacks."""
        self._node = node
        self._specs = {p.name: p for p in specs}
        self._on_change = on_change
        self.invalid_at_start = 0
        self.refused = 0
        self._last_refused = -float('inf')
        self.values: Dict[str, Any] = {}
        for spec in specs:
            param = node.declare_parameter(spec.name, spec.default, ParameterDescriptor(
                description=spec.description, read_only=spec.read_only, dynamic_typing=True))
            value = param.value
            reason = self._reason(spec, value)
            if reason:
                self.invalid_at_start += 1
                node.get_logger().error(
                    f'invalid parameter {spec.name}={value!r}: {reason}; '
                    f'using the default {spec.default!r}')
                value = spec.default
            self.values[spec.name] = self._coerce(spec, value)
        guard = getattr(node, 'guard', None)
        validate, apply = self._set_callback, self._post_set_callback
        if guard is not None:
            validate = guard.wrap(validate, fallback=lambda _: SetParametersResult(
                successful=False, reason='internal error while validating (see the log)'))
            apply = guard.wrap(apply)
        node.add_on_set_parameters_callback(validate)
        node.add_post_set_parameters_callback(apply)

    def __getitem__(self, name: str):
        """Return the value in force of parameter `name`."""
        return self.values[name]

    @property
    def invalid_count(self) -> int:
        """Invalid values so far: replaced at start-up plus refused at run time."""
        return self.invalid_at_start + self.refused

    def status(self) -> Optional[Tuple[int, str]]:
        """(WARN, why) while a start-up value is invalid or within REFUSED_HOLD s of a refusal."""
        if self.invalid_at_start:
            return WARN, f'{self.invalid_at_start} invalid start-up parameter(s), defaults used'
        if time.monotonic() - self._last_refused < REFUSED_HOLD:
            return WARN, 'a parameter set was refused'
        return None

    def diagnostics(self) -> Dict[str, str]:
        """Key-values for /diagnostics."""
        return {'invalid_parameters': str(self.invalid_at_start),
                'refused_parameter_sets': str(self.refused)}

    @staticmethod
    def _reason(spec: Param, value) -> Optional[str]:
        # bool is an int in Python: `reject_threshold:=true` must not become 1.0
        number = isinstance(value, int) and not isinstance(value, bool)
        if type(value) is not type(spec.default) and not (
                isinstance(spec.default, float) and number):
            return f'must be of type {type(spec.default).__name__}'
        return spec.check(value) if spec.check else None

    @staticmethod
    def _coerce(spec: Param, value):
        return float(value) if isinstance(spec.default, float) else value

    def _set_callback(self, parameters) -> SetParametersResult:
        for p in parameters:
            spec = self._specs.get(p.name)
            reason = spec and self._reason(spec, p.value)
            if reason:
                self.refused += 1
                self._last_refused = time.monotonic()
                message = f'invalid parameter {p.name}={p.value!r}: {reason}'
                self._node.get_logger().error(message)
                return SetParametersResult(successful=False, reason=message)
        return SetParametersResult(successful=True)

    def _post_set_callback(self, parameters) -> None:
        changed = {p.name: self._coerce(self._specs[p.name], p.value)
                   for p in parameters if p.name in self._specs
                   and self._coerce(self._specs[p.name], p.value) != self.values[p.name]}
        self.values.update(changed)
        if changed and self._on_change:
            self._on_change(changed)
