"""Synthetic speech with espeak-ng (Debian package): test lines, the demo's spoken lines.

Synthetic voices are not people: figures measured on them say how the chain works, not how well
it hears a cook.
"""
import io
import shutil
import subprocess
import wave
from dataclasses import dataclass
from typing import Tuple

import numpy as np

ESPEAK = 'espeak-ng'


@dataclass(frozen=True)
class Voice:
    """An espeak-ng voice (name+variant) and speaking rate in words per minute."""

    name: str = 'en-us'
    speed: int = 160


# The evaluation's voices: two accents, a female variant, slow and fast speech.
VOICES = (Voice('en-us', 160), Voice('en-gb', 140), Voice('en-us+f3', 180),
          Voice('en-gb-scotland', 150))


def espeak_available() -> bool:
    """Whether the espeak-ng executable is on PATH."""
    return shutil.which(ESPEAK) is not None


def speak(text: str, voice: Voice = Voice()) -> Tuple[np.ndarray, int]:
    """Return (mono int16 samples, sample rate) of `text` spoken by espeak-ng.

    Raises:
        FileNotFoundError: espeak-ng is not installed (scripts/setup.sh installs it).
    """
    if not espeak_available():
        raise FileNotFoundError('espeak-ng is not installed (apt-get install espeak-ng)')
    wav = subprocess.run([ESPEAK, '-v', voice.name, '-s', str(voice.speed), '--stdout', text],
                         check=True, capture_output=True).stdout
    # espeak-ng streams its WAV with unknown length fields; take the samples after the header
    with wave.open(io.BytesIO(wav), 'rb') as f:
        rate = f.getframerate()
    return np.frombuffer(wav[44:], dtype='<i2').astype(np.int16), rate
