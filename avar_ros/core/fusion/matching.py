"""Temporal matching of event-based audio results to vision windows (SPEC 3 "Fusion").

A vision result covers [window_start, end]. An audio result counts for it when its utterance ended
inside the window or at most `memory` before it: end_a in [window_start - memory, end]. Times are
int nanoseconds (core/stamps.py), so a boundary stamp matches exactly.
When several qualify, the one whose utterance ended LAST wins: a later sentence is fresher evidence
and corrects an earlier one ("I'll cut it - no, peel it first"); averaging would blur exactly that.
"""
import bisect
from typing import Any, List, Optional, Tuple


class AudioBuffer:
    """A bounded buffer of audio results ordered by utterance end time (int ns)."""

    def __init__(self, capacity: int = 32):
        """Keep at most `capacity` results; the oldest (by utterance end) go first."""
        if capacity < 1:
            raise ValueError(f'capacity must be >= 1, got {capacity}')
        self.capacity = capacity
        self._ends: List[int] = []
        self._items: List[Any] = []

    def __len__(self) -> int:
        """Return the number of buffered results."""
        return len(self._items)

    def add(self, end: int, item: Any) -> None:
        """Buffer `item`, an audio result whose utterance ended at `end`."""
        index = bisect.bisect_right(self._ends, end)
        self._ends.insert(index, end)
        self._items.insert(index, item)
        if len(self._items) > self.capacity:
            del self._ends[0], self._items[0]

    def matching(self, window_start: int, window_end: int,
                 memory: int) -> List[Tuple[int, Any]]:
        """Return (end, item) of every result with end in [window_start - memory, window_end]."""
        low = bisect.bisect_left(self._ends, window_start - memory)
        high = bisect.bisect_right(self._ends, window_end)
        return list(zip(self._ends[low:high], self._items[low:high]))

    def latest(self, window_start: int, window_end: int, memory: int) -> Optional[Any]:
        """Return the matching result whose utterance ended last, or None."""
        found = self.matching(window_start, window_end, memory)
        return found[-1][1] if found else None

    def drop_before(self, time: int) -> None:
        """Forget results whose utterance ended before `time` (no window can use them)."""
        index = bisect.bisect_left(self._ends, time)
        del self._ends[:index], self._items[:index]


class GraceQueue:
    """Vision results that wait up to `grace` seconds for late audio, released in arrival order.

    An utterance that ended inside a window may reach the fusion after the window's vision result
    (the recogniser needs time after the end of speech). A result is held until `grace` seconds
    (monotonic clock) after its arrival, or until an audio result whose utterance ended at or
    after the window's end has arrived: audio results come in order of their end, so nothing that
    ended inside the window can still be on its way. `grace` 0 releases every result at once.
    """

    def __init__(self, grace: float = 0.0):
        """Wait at most `grace` seconds (>= 0) per vision result."""
        if grace < 0:
            raise ValueError(f'grace must be >= 0 seconds, got {grace}')
        self.grace = float(grace)
        self._waiting: List[Tuple[float, float, Any]] = []  # (deadline, window end, item)
        self.audio_end = float('-inf')  # end of the latest utterance heard so far

    def __len__(self) -> int:
        """Return the number of waiting results."""
        return len(self._waiting)

    def heard(self, end: float) -> None:
        """Note an audio result (accepted or rejected) whose utterance ended at `end`."""
        self.audio_end = max(self.audio_end, end)

    def push(self, window_end: float, item: Any, now: float) -> None:
        """Hold `item`, a vision result whose window ended at `window_end`, arrived at `now`."""
        self._waiting.append((now + self.grace, window_end, item))

    def ready(self, now: float) -> List[Any]:
        """Return the results that need wait no longer at `now`, oldest first (FIFO order)."""
        out = []
        while self._waiting and (self._waiting[0][0] <= now
                                 or self._waiting[0][1] <= self.audio_end):
            out.append(self._waiting.pop(0)[2])
        return out
