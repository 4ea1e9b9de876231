"""Plain audio helpers: chunk checks, down-mixing, resampling, WAV files, noise, integer stamps.

Samples are int16 as on the wire (avar_msgs/AudioChunk) or float32 in [-1, 1] for the recogniser.
Times are integer nanoseconds, never float seconds (SPEC section 7).
"""
import wave
from math import gcd
from pathlib import Path
from typing import Optional, Tuple

import numpy as np

from avar_ros.core.stamps import NS_PER_S as NS

MIN_RATE, MAX_RATE = 8000, 48000  # Hz accepted on /audio
RECOGNISER_RATE = 16000  # Hz, what Whisper takes


def chunk_problem(sample_rate: int, channels: int, n_samples: int,
                  max_seconds: float) -> Optional[str]:
    """Return why a chunk cannot be used, or None.

    Reasons: 'rate', 'channels', 'empty', 'interleave', 'huge'.

    Args:
        sample_rate: Hz; 8000-48000 accepted.
        channels: interleaved channels, >= 1.
        n_samples: length of the interleaved sample array.
        max_seconds: longer chunks are refused (a stuck driver, a corrupt message).
    """
    if not MIN_RATE <= sample_rate <= MAX_RATE:
        return 'rate'
    if channels < 1:
        return 'channels'
    if n_samples == 0:
        return 'empty'
    if n_samples % channels:
        return 'interleave'
    if n_samples / channels > max_seconds * sample_rate:
        return 'huge'
    return None


def to_mono(samples, channels: int) -> np.ndarray:
    """Return the mean over the interleaved channels as float32 in [-1, 1]."""
    x = np.asarray(samples, dtype=np.int16).astype(np.float32) / 32768.0
    return x.reshape(-1, channels).mean(axis=1) if channels > 1 else x


def resample(x: np.ndarray, rate: int, target: int = RECOGNISER_RATE) -> np.ndarray:
    """Return float32 `x` resampled from `rate` to `target` Hz (polyphase, anti-aliased)."""
    if rate == target:
        return np.asarray(x, dtype=np.float32)
    from scipy.signal import resample_poly
    g = gcd(int(rate), int(target))
    return resample_poly(x, target // g, rate // g).astype(np.float32)


def sample_time_ns(anchor_ns: int, offset: int, rate: int) -> int:
    """Return the capture time of the sample `offset` samples after the one stamped `anchor_ns`."""
    return anchor_ns + offset * NS // rate


def read_wav(path) -> Tuple[np.ndarray, int, int]:
    """Return (interleaved int16 samples, sample rate, channels) of a 16-bit PCM WAV file.

    Raises:
        ValueError: not a 16-bit PCM WAV file.
    """
    try:
        with wave.open(str(path), 'rb') as f:
            if f.getsampwidth() != 2:
                raise ValueError(f'{path}: {8 * f.getsampwidth()}-bit samples, need 16-bit PCM')
            data = np.frombuffer(f.readframes(f.getnframes()), dtype='<i2').astype(np.int16)
            return data, f.getframerate(), f.getnchannels()
    except (wave.Error, EOFError) as err:
        raise ValueError(f'{path}: not a PCM WAV file ({err})') from None


def write_wav(path, samples: np.ndarray, rate: int, channels: int = 1) -> Path:
    """Write interleaved int16 `samples` as a PCM WAV file and return its path."""
    with wave.open(str(path), 'wb') as f:
        f.setnchannels(channels)
        f.setsampwidth(2)
        f.setframerate(rate)
        f.writeframes(np.asarray(samples, dtype='<i2').tobytes())
    return Path(path)


def to_int16(x: np.ndarray) -> np.ndarray:
    """Return float samples in [-1, 1] as int16 (clipped)."""
    return np.clip(np.round(np.asarray(x) * 32767.0), -32768, 32767).astype(np.int16)


def speech_power(x: np.ndarray) -> float:
    """Mean power of the non-silent samples (espeak-ng writes exact zeros between words)."""
    voiced = np.asarray(x, dtype=np.float64)[np.abs(x) > 1e-4]
    return float(np.mean(voiced ** 2)) if len(voiced) else 0.0


def add_noise(x: np.ndarray, snr_db: float, rng: np.random.Generator,
              reference_power: Optional[float] = None) -> np.ndarray:
    """Return float `x` plus white noise `snr_db` below the speech power (or `reference_power`)."""
    power = speech_power(x) if reference_power is None else reference_power
    sigma = np.sqrt(power / 10.0 ** (snr_db / 10.0)) if power > 0 else 1e-4
    return (np.asarray(x, dtype=np.float32)
            + rng.normal(0.0, sigma, len(x)).astype(np.float32))


class SampleClock:
    """Stamps sound-card blocks by counting samples, so that consecutive stamps never jitter.

    The first block is stamped with the wall clock minus its duration; later ones with that anchor
    plus the samples counted since. When the count drifts from the wall clock by more than
    `max_drift` seconds (sound-card and system clocks differ), the clock re-anchors.
    """

    def __init__(self, rate: int, max_drift: float = 0.1):
        """Count at `rate` Hz."""
        self.rate, self.max_drift_ns = int(rate), int(max_drift * NS)
        self._anchor: Optional[int] = None
        self._count = 0

    def stamp(self, now_ns: int, frames: int) -> int:
        """Return the capture time of the first sample of `frames` samples received at now_ns."""
        wall = now_ns - frames * NS // self.rate
        if self._anchor is None or abs(sample_time_ns(self._anchor, self._count, self.rate)
                                       - wall) > self.max_drift_ns:
            self._anchor, self._count = wall, 0
        stamp = sample_time_ns(self._anchor, self._count, self.rate)
        self._count += frames
        return stamp
