"""Replay schedule of a recording: which frames and utterances are due, on a drift-free clock.

Every due time is computed from the replay start (offset = (t - t0) / rate, plus one pass length
per loop), never by accumulating sleeps, so a slow callback delays one message, not the rest.
"""
from dataclasses import dataclass
from typing import List

import numpy as np

from avar_ros.core.data.sequence import SkeletonSequence

FRAME, UTTERANCE = 'frame', 'utterance'


@dataclass(frozen=True)
class ReplayEvent:
    """One message to publish: `time` = seconds after the replay start (also its stamp offset).

    For an utterance `time` is its mapped end and `start` its mapped start.
    """

    time: float
    kind: str
    index: int
    start: float
    loop: int


class ReplaySchedule:
    """Frames at their recorded rate and utterances at their ends, scaled by `rate`, looped."""

    def __init__(self, sequence: SkeletonSequence, rate: float = 1.0, loop: bool = False):
        """Order the recording's events.

        Raises:
            ValueError: empty recording or rate <= 0.
        """
        if len(sequence) == 0:
            raise ValueError('the recording has no frames')
        if rate <= 0:
            raise ValueError(f'rate must be > 0, got {rate}')
        self.rate, self.loop = float(rate), loop
        t0 = float(sequence.stamps[0])
        steps = np.diff(sequence.stamps)
        frame_period = float(np.median(steps)) if len(steps) else 1.0 / 30.0
        # one pass lasts from the first frame to one frame period after the last
        self.pass_length = (sequence.duration + frame_period) / self.rate
        events = [(float(s - t0) / self.rate, 0, FRAME, i, float(s - t0) / self.rate)
                  for i, s in enumerate(sequence.stamps)]
        events += [(max(u.end - t0, 0.0) / self.rate, 1, UTTERANCE, i,
                    max(u.start - t0, 0.0) / self.rate)
                   for i, u in enumerate(sequence.utterances)]
        events.sort()
        self._events = [(time, kind, index, start) for time, _, kind, index, start in events]
        self._next = 0
        self._pass = 0
        self.frames = len(sequence)

    @property
    def finished(self) -> bool:
        """Whether every event was handed out (never when looping)."""
        return not self.loop and self._next >= len(self._events)

    @property
    def loops_done(self) -> int:
        """Number of completed passes."""
        return self._pass

    def due(self, elapsed: float) -> List[ReplayEvent]:
        """Return the events due at `elapsed` seconds after the start, each exactly once."""
        out = []
        while not self.finished:
            time, kind, index, start = self._events[self._next]
            shift = self._pass * self.pass_length
            if time + shift > elapsed:
                break
            out.append(ReplayEvent(time + shift, kind, index, start + shift, self._pass))
            self._next += 1
            if self._next == len(self._events) and self.loop:
                self._next, self._pass = 0, self._pass + 1
        return out

    def next_time(self) -> float:
        """Return the time of the next event (inf when finished)."""
        if self.finished:
            return float('inf')
        return self._events[self._next][0] + self._pass * self.pass_length
