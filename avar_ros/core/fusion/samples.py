"""Aligned fusion samples: each vision window gets a synthetic spoken line (or silence).

For every window, with the given rates: no speech, a line naming the true activity, a neutral line
(names no activity) or a line naming another activity. The line goes through the real audio
classifier. What reaches the fusion follows the audio node: no verb (no prediction) publishes
nothing and a rejected answer ("unknown", best similarity below `min_similarity`) is not fused, so
both give p_a = 0 exactly like silence.

A recogniser is sometimes unsure, and then sometimes wrong: a share `unsure` of the spoken lines
is heard with a confidence c drawn uniformly from `UNSURE_CONFIDENCE`, and such a line is misheard
with probability 1 - c (it is replaced by a line naming a random activity), so that c means what
it says and the fusion learns what an unsure transcript is worth. The other lines have c = 1.
"""
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from avar_ros.core.activities import ActivityClass, UNKNOWN
from avar_ros.core.data.spoken_lines import neutral_line, spoken_line

KINDS = ('silent', 'right', 'neutral', 'wrong')
UNSURE_CONFIDENCE = (0.2, 0.9)  # range of the confidence of an unsure transcript


@dataclass
class FusionSamples:
    """N aligned samples over C classes."""

    y: np.ndarray             # (N,) true class index
    p_vision: np.ndarray      # (N, C) vision probabilities of the window
    similarities: np.ndarray  # (N, C) audio cosine similarities (zeros where no verb)
    has_speech: np.ndarray    # (N,) bool: an accepted audio answer reaches the fusion
    named: np.ndarray         # (N,) class index the line names, -1 for silence / neutral lines
    kind: np.ndarray          # (N,) one of KINDS
    confidence: np.ndarray    # (N,) recogniser confidence of the transcript (1 for silence)
    texts: Sequence[str]      # (N,) the spoken line ('' for silence)


def build_samples(y: np.ndarray, p_vision: np.ndarray, activities: Sequence[ActivityClass],
                  classifier, rng: np.random.Generator, rates: Sequence[float],
                  split: str = 'any', unsure: float = 0.0) -> FusionSamples:
    """Draw a line per window and classify it.

    Args:
        y: (N,) true class indices into `activities`.
        p_vision: (N, C) vision probabilities of the windows.
        activities: the C classes (their order is the label order of every vector).
        classifier: `classify(text)` -> an object with `prediction` (None = no evidence) and
            `similarities` (label -> cosine), as `avar_ros.core.audio.classifier.AudioClassifier`.
        rng: source of randomness.
        rates: probabilities of the KINDS (silent, right, neutral, wrong); they must sum to 1.
        split: template half of the spoken lines ('train' for fitting, 'test' for evaluation).
        unsure: share of spoken lines heard with a confidence below 1 (module docstring).
    """
    if len(rates) != len(KINDS) or min(rates) < 0 or abs(sum(rates) - 1.0) > 1e-6:
        raise ValueError(f'rates of {KINDS} must be >= 0 and sum to 1, got {list(rates)}')
    if not 0.0 <= unsure <= 1.0:
        raise ValueError(f'unsure must lie in [0, 1], got {unsure}')
    labels = [a.label for a in activities]
    n, c = len(y), len(labels)
    similarities, has_speech = np.zeros((n, c)), np.zeros(n, bool)
    named, kinds, texts = np.full(n, -1), rng.choice(KINDS, size=n, p=rates), []
    confidence = np.ones(n)
    for i, (truth, kind) in enumerate(zip(y, kinds)):
        if kind == 'silent':
            texts.append('')
            continue
        if kind == 'neutral':
            text = neutral_line(rng, split)
        else:
            named[i] = truth if kind == 'right' else (truth + rng.integers(1, c)) % c
            text = spoken_line(activities[named[i]], rng, split)
        if rng.random() < unsure:
            confidence[i] = rng.uniform(*UNSURE_CONFIDENCE)
            if rng.random() >= confidence[i]:
                text = spoken_line(activities[rng.integers(c)], rng, split)
        texts.append(text)
        result = classifier.classify(text)
        if result.prediction is not None:
            similarities[i] = [result.similarities[label] for label in labels]
            has_speech[i] = result.prediction.label != UNKNOWN
    return FusionSamples(np.asarray(y), np.asarray(p_vision, dtype=np.float64), similarities,
                         has_speech, named, kinds, confidence, texts)
