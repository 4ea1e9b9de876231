"""Voice-activity and endpoint detection on a stream of stamped audio, with exact integer stamps.

Frame energy against an adaptive noise floor, with hysteresis: an utterance starts after
`onset_frames` frames louder than floor + `start_db`, lasts while frames stay above floor +
`stop_db`, and ends after `end_silence` s below it. After `speculate_silence` s of a pause a
speculative segment is emitted, so that the recogniser can decode while the endpoint is still
being confirmed (SPEC section 7: the transcript comes soon after the speech ends).

Stamps: every sample's capture time is the stamp of its chunk plus its index / rate, in integer
nanoseconds. An utterance starts at the first sample of its first loud frame and ends just after
the last sample of its last loud frame.
"""
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from avar_ros.core.speech.audio import NS, sample_time_ns


@dataclass(frozen=True)
class EndpointConfig:
    """Tunables of the endpointer (seconds and dB)."""

    frame: float = 0.02            # analysis frame, s
    start_db: float = 9.0          # an onset frame is this much louder than the noise floor, dB
    stop_db: float = 5.0           # a frame counts as speech while this much above the floor, dB
    min_level_db: float = -55.0    # frames quieter than this (dB full scale) are never speech
    onset_frames: int = 2          # consecutive onset frames that start an utterance
    end_silence: float = 0.3       # a pause this long ends the utterance, s
    speculate_silence: float = 0.1  # a pause this long emits a speculative segment, s
    pre_roll: float = 0.2          # audio kept before the onset for the recogniser, s
    min_speech: float = 0.2        # shorter utterances (clicks, bumps) are dropped, s
    max_utterance: float = 15.0    # longer speech is cut into utterances of this length, s
    max_gap: float = 0.5           # a jump forward in the stamps this long ends the utterance, s
    floor_rise: float = 0.02       # per-frame rate at which the noise floor follows louder frames
    floor_fall: float = 0.3        # per-frame rate at which it follows quieter frames

    def check(self) -> None:
        """Raise ValueError naming the first tunable out of range."""
        for name in ('frame', 'end_silence', 'min_speech', 'max_utterance', 'max_gap'):
            if getattr(self, name) <= 0:
                raise ValueError(f'{name} must be > 0, got {getattr(self, name)}')
        if not 0 < self.speculate_silence <= self.end_silence:
            raise ValueError('speculate_silence must lie in (0, end_silence]')
        if self.stop_db > self.start_db:
            raise ValueError('stop_db must be <= start_db (hysteresis)')


@dataclass(frozen=True)
class Segment:
    """One utterance (final) or the utterance so far at a pause (speculative).

    `audio` is mono float32 at `rate` from the pre-roll to the newest sample; `speech_end` counts
    the samples of the stream up to the end of the speech, so a final segment whose `serial` and
    `speech_end` equal a speculative one's holds the same speech.
    """

    serial: int
    start_ns: int
    end_ns: int
    audio: np.ndarray
    rate: int
    final: bool
    speech_end: int


class Endpointer:
    """Splits a stream of (samples, stamp) chunks into utterances; see the module docstring."""

    def __init__(self, config: EndpointConfig = EndpointConfig()):
        """Start with an empty stream."""
        config.check()
        self.config = config
        self.rate: Optional[int] = None
        self.dropped_short = 0
        self._serial = 0
        self._reset_stream(None)

    def _reset_stream(self, rate: Optional[int]) -> None:
        self.rate = rate
        c = self.config
        self._frame_len = max(1, int(round(rate * c.frame))) if rate else 1
        self._pending = np.zeros(0, np.float32)
        self._samples = 0  # samples of the stream taken so far (framed or pending)
        self._framed = 0   # samples of the stream framed so far
        self._anchors = []  # (sample index, stamp ns) of each chunk still needed
        self._floor: Optional[float] = None
        self._ring: List[np.ndarray] = []  # last frames before an onset (pre-roll)
        self._onset = 0
        self._reset_utterance()

    def _reset_utterance(self) -> None:
        self._speaking = False
        self._audio: List[np.ndarray] = []
        self._start = self._speech_end = 0
        self._silence = 0

    def _frames(self, seconds: float) -> int:
        return max(1, int(round(seconds / self.config.frame)))

    def time_ns(self, index: int) -> int:
        """Capture time of sample `index` of the stream (integer ns)."""
        anchor, stamp = next((a, s) for a, s in reversed(self._anchors) if a <= index)
        return sample_time_ns(stamp, index - anchor, self.rate)

    def expected_ns(self) -> Optional[int]:
        """Capture time the next chunk should carry (None before the first chunk)."""
        return self.time_ns(self._samples) if self._anchors else None

    def push(self, mono: np.ndarray, stamp_ns: int, rate: int) -> List[Segment]:
        """Take one chunk of mono samples captured from `stamp_ns`; return the segments it closed.

        A new rate or a jump forward of more than `max_gap` ends the stream's utterance first.
        A stamp that goes back is the caller's to refuse (see `expected_ns`).
        """
        out: List[Segment] = []
        expected = self.expected_ns()
        if rate != self.rate or (expected is not None
                                 and stamp_ns - expected > self.config.max_gap * NS):
            out += self.flush()
            self._reset_stream(rate)
        self._anchors.append((self._samples, int(stamp_ns)))
        self._samples += len(mono)
        self._pending = np.concatenate([self._pending, np.asarray(mono, np.float32)])
        n = self._frame_len
        while len(self._pending) >= n:
            frame, self._pending = self._pending[:n], self._pending[n:]
            segment = self._frame(frame)
            self._framed += n
            if segment is not None:
                out.append(segment)
        self._prune()
        return out

    def flush(self) -> List[Segment]:
        """End the current utterance now (end of stream); return it when long enough."""
        segment = self._finish() if self._speaking else None
        return [segment] if segment is not None else []

    def cancel(self) -> None:
        """Drop the current utterance and the pre-roll (e.g. while the robot itself speaks)."""
        self._ring = []
        self._onset = 0
        self._reset_utterance()

    def _frame(self, frame: np.ndarray) -> Optional[Segment]:
        c = self.config
        level = 10.0 * np.log10(float(np.mean(frame.astype(np.float64) ** 2)) + 1e-12)
        if self._floor is None:
            self._floor = level
        loud = level > max(self._floor + c.stop_db, c.min_level_db)
        if self._speaking:
            self._audio.append(frame)
            if loud:
                self._silence = 0
                self._speech_end = self._framed + len(frame)
            else:
                self._silence += 1
            if self._framed + len(frame) - self._start >= c.max_utterance * self.rate:
                return self._finish()
            if self._silence == self._frames(c.end_silence):
                return self._finish()
            if self._silence == self._frames(c.speculate_silence):
                return self._segment(final=False)
            return None
        self._ring = (self._ring + [frame])[-(self._frames(c.pre_roll) + c.onset_frames):]
        self._onset = self._onset + 1 if level > max(self._floor + c.start_db,
                                                     c.min_level_db) else 0
        if self._onset >= c.onset_frames:
            self._speaking = True
            self._serial += 1
            self._start = self._framed + len(frame) - c.onset_frames * len(frame)
            self._speech_end = self._framed + len(frame)
            self._audio, self._ring, self._onset = self._ring, [], 0
        else:
            rate = c.floor_fall if level < self._floor else c.floor_rise
            self._floor += rate * (level - self._floor)
        return None

    def _segment(self, final: bool) -> Segment:
        audio = np.concatenate(self._audio) if self._audio else np.zeros(0, np.float32)
        return Segment(self._serial, self.time_ns(self._start), self.time_ns(self._speech_end),
                       audio, self.rate, final, self._speech_end)

    def _finish(self) -> Optional[Segment]:
        long_enough = self._speech_end - self._start >= self.config.min_speech * self.rate
        segment = self._segment(final=True) if long_enough else None
        self.dropped_short += not long_enough
        self._reset_utterance()
        return segment

    def _prune(self) -> None:
        """Forget chunk anchors older than the oldest sample a segment can still need."""
        keep = self._start if self._speaking else self._framed - self._frame_len * (
            len(self._ring) + 1)
        while len(self._anchors) > 1 and self._anchors[1][0] <= keep:
            self._anchors.pop(0)
