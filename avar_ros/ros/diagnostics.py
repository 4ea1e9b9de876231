"""One DiagnosticStatus per node on /diagnostics, about once a second."""
import time
from collections import Counter, deque
from typing import Callable, Dict, Tuple

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from avar_ros.ros.topics import DIAGNOSTICS

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class ProcessingTimer:
    """Keeps the last processing times (seconds) and reports their median and maximum in ms."""

    def __init__(self, size: int = 200):
        """Keep the most recent `size` durations."""
        self._times = deque(maxlen=size)
        self._start = None

    def __enter__(self):
        """Start timing."""
        self._start = time.perf_counter()
        return self

    def __exit__(self, *exc):
        """Stop timing and record the duration."""
        self._times.append(time.perf_counter() - self._start)
        return False

    def median_ms(self, min_samples: int = 1):
        """Median processing time in ms, or None with fewer than `min_samples` durations."""
        return float(np.median(self._times)) * 1e3 if len(self._times) >= min_samples else None

    def summary(self) -> Dict[str, str]:
        """Return median and max processing time in milliseconds as key-values."""
        if not self._times:
            return {'processing_ms_median': 'n/a', 'processing_ms_max': 'n/a'}
        t = np.asarray(self._times) * 1e3
        return {'processing_ms_median': f'{np.median(t):.3f}',
                'processing_ms_max': f'{t.max():.3f}'}


class NodeDiagnostics:
    """Publishes the node's health: `status_fn` returns (level, message, extra key-values).

    `counters` holds named event counts (frames in, rejected, ...) that are published with it.
    The level is raised by the node's callback guard (ERROR for a while after a callback error,
    see `guard.GuardedNode`) and its parameters (WARN, see `params.NodeParameters`) when the
    node has them (`node.guard`, `node.params`).
    """

    def __init__(self, node, status_fn: Callable[[], Tuple[int, str, Dict[str, str]]],
                 period: float = 1.0):
        """Create the publisher and the timer on `node`."""
        self.counters: Counter = Counter()
        self.timer = ProcessingTimer()
        self._node = node
        self._status_fn = status_fn
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS, 10)
        self._handle = node.create_timer(period, self.publish)

    def status(self) -> DiagnosticStatus:
        """Return this node's DiagnosticStatus now."""
        level, message, extra = self._status_fn()
        values = {**{k: str(v) for k, v in sorted(self.counters.items())},
                  **self.timer.summary(), **extra}
        guard, params = getattr(self._node, 'guard', None), getattr(self._node, 'params', None)
        if guard is not None:
            values['callback_errors'] = str(guard.errors)
        if params is not None:
            values.update(params.diagnostics())
        for source in (guard, params):
            raised = source.status() if source is not None else None
            if raised and raised[0] > level:
                level, message = raised[0], f'{raised[1]}; {message}'
        # /diagnostics is global: a namespaced node says which one it is ('left/fusion')
        name = self._node.get_fully_qualified_name().lstrip('/')
        return DiagnosticStatus(
            level=level, name=name, message=message, hardware_id='avar_ros',
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])

    def publish(self) -> None:
        """Publish one DiagnosticArray with this node's status."""
        array = DiagnosticArray(status=[self.status()])
        array.header.stamp = self._node.get_clock().now().to_msg()
        self._publisher.publish(array)


class ReasonLogger:
    """Logs a warning at most once per `period` seconds for each distinct reason."""

    def __init__(self, logger, period: float = 5.0):
        """Wrap an rclpy logger."""
        self._logger = logger
        self._period = period
        self._last: Dict[str, float] = {}

    def warning(self, reason: str, message: str) -> None:
        """Log `message` unless `reason` was logged less than `period` seconds ago."""
        now = time.monotonic()
        if now - self._last.get(reason, -np.inf) >= self._period:
            self._last[reason] = now
            self._logger.warning(message)
