"""Audio for a replayed session: one track (a WAV, or the spoken lines synthesised), in chunks.

Chunk k holds samples [k * n, (k + 1) * n) and is due once its last sample has been captured,
at (k + 1) * n / rate seconds after the replay start; its stamp is the capture time of its first
sample, start + k * n / rate, in integer nanoseconds.
"""
from typing import List, Sequence, Tuple

import numpy as np

from avar_ros.core.speech.audio import add_noise, resample, sample_time_ns, to_int16
from avar_ros.core.speech.synthesis import speak, Voice

BACKGROUND = 3e-4  # standard deviation of the room noise under synthetic lines (about -70 dBFS)


def synthesise_track(utterances: Sequence, duration: float, rate: int = 16000,
                     voice: Voice = Voice(), seed: int = 0,
                     snr_db: float = float('inf')) -> Tuple[np.ndarray, List[Tuple[float, float]]]:
    """Return a mono int16 track with each utterance's text spoken from its `start`.

    Args:
        utterances: objects with `start` (seconds from the track start) and `text`.
        duration: seconds of the track; it is extended when the last line runs longer.
        rate: sample rate of the track, Hz.
        voice: espeak-ng voice.
        seed: seed of the background noise.
        snr_db: white noise this far below the speech power (inf = faint room noise only).

    Returns:
        The samples, and per utterance the (start, end) seconds where its speech lies (first and
        last non-silent sample), which differ from the recording's times.
    """
    lines, spans = [], []
    for u in utterances:
        samples, line_rate = speak(u.text, voice)
        x = resample(samples.astype(np.float32) / 32768.0, line_rate, rate)
        voiced = np.flatnonzero(np.abs(samples) > 0)
        first, last = (voiced[0], voiced[-1] + 1) if len(voiced) else (0, 0)
        start = max(float(u.start), 0.0)
        lines.append((int(round(start * rate)), x))
        spans.append((start + first / line_rate, start + last / line_rate))
    length = max([int(round(duration * rate))] + [o + len(x) for o, x in lines])
    track = np.zeros(length, np.float32)
    for offset, x in lines:
        track[offset:offset + len(x)] += x
    rng = np.random.default_rng(seed)
    track = track + rng.normal(0.0, BACKGROUND, length).astype(np.float32)
    if np.isfinite(snr_db):
        power = float(np.mean(np.concatenate([x for _, x in lines]) ** 2)) if lines else 0.0
        track = add_noise(track, snr_db, rng, reference_power=power)
    return to_int16(track), spans


class AudioChunker:
    """Cuts a track into fixed chunks and says which are due at a given time (no drift)."""

    def __init__(self, samples: np.ndarray, rate: int, channels: int = 1,
                 chunk_seconds: float = 0.1):
        """Take interleaved int16 `samples`.

        Raises:
            ValueError: chunk_seconds gives less than one sample.
        """
        self.samples = np.asarray(samples, dtype=np.int16)
        self.rate, self.channels = int(rate), int(channels)
        self.chunk = int(round(chunk_seconds * rate))
        if self.chunk < 1:
            raise ValueError(f'chunk_seconds={chunk_seconds} is less than one sample')
        self.frames = len(self.samples) // self.channels
        self.count = -(-self.frames // self.chunk)
        self._next = 0

    @property
    def finished(self) -> bool:
        """Whether every chunk was handed out."""
        return self._next >= self.count

    def due(self, elapsed: float) -> List[Tuple[int, np.ndarray]]:
        """Return (stamp offset in ns, interleaved samples) of the chunks due by `elapsed` s."""
        out = []
        while not self.finished:
            end = min((self._next + 1) * self.chunk, self.frames)
            if end / self.rate > elapsed:
                break
            begin = self._next * self.chunk
            out.append((sample_time_ns(0, begin, self.rate),
                        self.samples[begin * self.channels:end * self.channels]))
            self._next += 1
        return out
