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
