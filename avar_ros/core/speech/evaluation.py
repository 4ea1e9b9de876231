"""Evaluation helpers for the speech chain: spoken test clips in noise, word error rate."""
import re
from dataclasses import dataclass
from typing import List, Sequence

import numpy as np

from avar_ros.core.speech.audio import add_noise, resample, RECOGNISER_RATE, speech_power, to_int16
from avar_ros.core.speech.rescoring import edit_distance
from avar_ros.core.speech.synthesis import speak, Voice

LEAD, TAIL = 0.6, 0.8  # s of noise before and after each spoken line


@dataclass(frozen=True)
class Clip:
    """One spoken line in noise: int16 samples at `rate`, and where its speech lies (s)."""

    samples: np.ndarray
    rate: int
    speech_start: float
    speech_end: float


def spoken_clip(text: str, voice: Voice, snr_db: float, rng: np.random.Generator,
                rate: int = RECOGNISER_RATE) -> Clip:
    """Return `text` spoken by espeak-ng, padded, in white noise `snr_db` below the speech."""
    samples, line_rate = speak(text, voice)
    voiced = np.flatnonzero(samples)
    x = resample(samples.astype(np.float32) / 32768.0, line_rate, rate)
    power = speech_power(x)
    lead, tail = int(LEAD * rate), int(TAIL * rate)
    x = add_noise(np.concatenate([np.zeros(lead, np.float32), x, np.zeros(tail, np.float32)]),
                  snr_db, rng, reference_power=power)
    first, last = (voiced[0], voiced[-1] + 1) if len(voiced) else (0, 0)
    return Clip(to_int16(x), rate, LEAD + first / line_rate, LEAD + last / line_rate)


def words(text: str) -> List[str]:
    """Lower-case words without punctuation ("I'm" stays one word)."""
    return re.findall(r"[a-z0-9']+", text.lower().replace('’', "'"))


def word_errors(reference: str, hypothesis: str) -> int:
    """Return the word-level edit distance (substitutions + insertions + deletions)."""
    return edit_distance(words(reference), words(hypothesis))


def names_activity(text: str, activity) -> bool:
    """Whether `text` holds a form of the activity's verb or a synonym (the word was heard)."""
    from avar_ros.core.data.spoken_lines import verb_forms
    heard = ' ' + ' '.join(words(text)) + ' '
    return any(f' {form} ' in heard for word in (activity.verb, *activity.synonyms)
               for form in verb_forms(word).values())


def word_error_rate(references: Sequence[str], hypotheses: Sequence[str]) -> float:
    """Return the corpus WER: total word errors over total reference words."""
    errors = sum(word_errors(r, h) for r, h in zip(references, hypotheses))
    return errors / max(sum(len(words(r)) for r in references), 1)
