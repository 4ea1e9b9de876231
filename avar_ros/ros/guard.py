"""The one callback guard: nothing that escapes a callback ends the node.

rclpy re-raises an exception out of `spin`, so one bad callback ends the process (and, in
avar_all_node, all four nodes). `GuardedNode` wraps every callback it is given (subscriptions,
timers, services; `NodeParameters` wraps the parameter callbacks with the same guard): an escaping
exception is logged with its traceback at most every `LOG_PERIOD` s per reason, counted as
`callback_errors`, and holds /diagnostics at ERROR for `ERROR_HOLD` s after the last one; then the
level falls back by itself (the count stays), so a transient fault does not mark the node broken
for ever while a persistent one keeps it at ERROR.
"""
import functools
import inspect
import time
import traceback
from typing import Callable, Optional, Tuple

from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node

LOG_PERIOD = 5.0  # s between two tracebacks of the same reason
ERROR_HOLD = 10.0  # s that /diagnostics stays at ERROR after the last callback error


class CallbackGuard:
    """Wraps callbacks; counts, logs (throttled per reason) and remembers what escapes them."""

    def __init__(self, logger=None, log_period: float = LOG_PERIOD, hold: float = ERROR_HOLD):
        """Log through `logger` (settable later: a node's logger exists only after its init)."""
        self.logger = logger
        self.log_period = log_period
        self.hold = hold
        self.errors = 0
        self.last_reason = ''
        self._last_error = -float('inf')
        self._logged = {}

    def wrap(self, callback: Callable, fallback: Optional[Callable] = None) -> Callable:
        """Return `callback` guarded; on an error it returns `fallback(*args)` (or None).

        A coroutine function stays one (rclpy awaits it: a service that waits on a worker).
        """
        if inspect.iscoroutinefunction(callback):
            @functools.wraps(callback)
            async def guarded_coroutine(*args, **kwargs):
                try:
                    return await callback(*args, **kwargs)
                except Exception as err:  # the point of the guard: nothing escapes
                    self.record(getattr(callback, '__qualname__', repr(callback)), err)
                    return fallback(*args) if fallback else None
            return guarded_coroutine

        @functools.wraps(callback)
        def guarded(*args, **kwargs):
            try:
                return callback(*args, **kwargs)
            except Exception as err:  # the point of the guard: nothing escapes
                self.record(getattr(callback, '__qualname__', repr(callback)), err)
                return fallback(*args) if fallback else None
        return guarded

    def record(self, where: str, err: Exception) -> None:
        """Count `err` raised in `where`; log its traceback unless this reason was just logged."""
        now = time.monotonic()
        reason = f'{where}: {type(err).__name__}'
        self.errors += 1
        self.last_reason = reason
        self._last_error = now
        if now - self._logged.get(reason, -float('inf')) >= self.log_period:
            self._logged[reason] = now
            text = ''.join(traceback.format_exception(type(err), err, err.__traceback__))
            if self.logger is not None:
                self.logger.error(f'callback error ({reason}), the node goes on; '
                                  f'{self.errors} so far:\n{text}')

    def status(self) -> Optional[Tuple[int, str]]:
        """(ERROR, why) within `hold` s of the last error, else None."""
        if time.monotonic() - self._last_error < self.hold:
            return DiagnosticStatus.ERROR, f'callback error: {self.last_reason}'
        return None


class GuardedNode(Node):
    """An rclpy Node whose subscription, timer and service callbacks all run under `self.guard`."""

    def __init__(self, node_name: str, **kwargs):
        """Create the guard first: Node.__init__ already creates services and subscriptions."""
        self.guard = CallbackGuard()
        super().__init__(node_name, **kwargs)
        self.guard.logger = self.get_logger()

    def create_subscription(self, msg_type, topic, callback, qos_profile, **kwargs):
        """Node.create_subscription with the callback guarded."""
        return super().create_subscription(msg_type, topic, self.guard.wrap(callback),
                                           qos_profile, **kwargs)

    def create_timer(self, timer_period_sec, callback, *args, **kwargs):
        """Node.create_timer with the callback guarded."""
        return super().create_timer(timer_period_sec, self.guard.wrap(callback), *args, **kwargs)

    def create_service(self, srv_type, srv_name, callback, **kwargs):
        """Node.create_service with the callback guarded; on an error the empty response goes."""
        return super().create_service(
            srv_type, srv_name,
            self.guard.wrap(callback, fallback=lambda request, response: response), **kwargs)
