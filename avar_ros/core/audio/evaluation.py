"""Evaluation of the audio classifier on generated spoken lines (synthetic, not real speech).

Each utterance is parsed and scored once (verb + similarities); the metrics for any
`min_similarity` follow from those scores, so the threshold is fitted on the 'train' template half
and reported on the disjoint 'test' half.
"""
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import UNKNOWN
from avar_ros.core.audio.classifier import AudioClassifier, softmax

NO_ANSWER = 'no answer'  # no content verb: the node publishes nothing
NEUTRAL = 'neutral'  # the true "label" of a line that names no activity


@dataclass(frozen=True)
class Scored:
    """One utterance: its true label (None = neutral), extracted verb and class similarities."""

    text: str
    label: Optional[str]
    verb: Optional[str]
    similarities: Optional[np.ndarray]


def score(classifier: AudioClassifier, items: Sequence[Tuple[str, Optional[str]]]) -> List[Scored]:
    """Parse and score each (text, label) item once."""
    out = []
    for text, label in items:
        result = classifier.classify(text)
        sims = (np.array([result.similarities[k] for k in classifier.labels])
                if result.prediction is not None else None)
        out.append(Scored(text, label, result.verb, sims))
    return out


def answer(item: Scored, labels: Sequence[str], min_similarity: float) -> str:
    """Return the label the classifier gives at `min_similarity`, UNKNOWN or NO_ANSWER."""
    if item.similarities is None:
        return NO_ANSWER
    best = int(np.argmax(item.similarities))
    return labels[best] if item.similarities[best] >= min_similarity else UNKNOWN


def metrics(scored: Sequence[Scored], labels: Sequence[str], min_similarity: float) -> Dict:
    """Accuracy, rejection rates and confusion matrix at `min_similarity`.

    Returns:
        dict with `accuracy` (activity lines answered with their label), `accepted_accuracy`
        (among the activity lines that were not rejected), `false_rejection` (activity lines
        answered unknown or not at all), `neutral_rejection` (neutral lines rejected: the higher
        the better), `overall` (all lines; a neutral line counts as right when rejected),
        `confusion` (rows: labels + neutral, columns: labels + unknown + no answer) and counts.
    """
    rows = list(labels) + [NEUTRAL]
    columns = list(labels) + [UNKNOWN, NO_ANSWER]
    confusion = np.zeros((len(rows), len(columns)), dtype=int)
    for item in scored:
        truth = item.label if item.label is not None else NEUTRAL
        confusion[rows.index(truth), columns.index(answer(item, labels, min_similarity))] += 1
    activity, neutral = confusion[:-1], confusion[-1]
    n_activity, n_neutral = int(activity.sum()), int(neutral.sum())
    correct = int(np.trace(activity[:, :len(labels)]))
    rejected = int(activity[:, len(labels):].sum())
    neutral_rejected = int(neutral[len(labels):].sum())
    return {
        'min_similarity': float(min_similarity),
        'accuracy': correct / max(n_activity, 1),
        'accepted_accuracy': correct / max(n_activity - rejected, 1),
        'false_rejection': rejected / max(n_activity, 1),
        'neutral_rejection': neutral_rejected / max(n_neutral, 1),
        'overall': (correct + neutral_rejected) / max(n_activity + n_neutral, 1),
        'no_verb_rate': int(confusion[:, -1].sum()) / max(len(scored), 1),
        'confusion': confusion.tolist(), 'rows': rows, 'columns': columns,
        'n_activity': n_activity, 'n_neutral': n_neutral,
    }


def fit_min_similarity(scored: Sequence[Scored], labels: Sequence[str],
                       grid=np.round(np.arange(0.0, 1.0, 0.02), 2)) -> float:
    """Return the threshold of `grid` with the best overall accuracy (ties: the lower one)."""
    overall = [metrics(scored, labels, t)['overall'] for t in grid]
    return float(grid[int(np.argmax(overall))])


def fit_temperature(scored: Sequence[Scored], labels: Sequence[str],
                    grid=np.geomspace(0.005, 1.0, 40)) -> float:
    """Return the temperature of `grid` with the lowest mean negative log-likelihood.

    Only activity lines with a verb count: the temperature shapes probabilities, not the answer.
    """
    rows = [(labels.index(s.label), s.similarities) for s in scored
            if s.label is not None and s.similarities is not None]
    if not rows:
        raise ValueError('no activity line with a verb to fit the temperature on')
    nll = [np.mean([-np.log(max(softmax(sims, t)[i], 1e-12)) for i, sims in rows]) for t in grid]
    return float(grid[int(np.argmin(nll))])


def wilson(p: float, n: int, z: float = 1.96) -> tuple:
    """Return the 95 % Wilson score interval (low, high) of a share `p` over `n` trials."""
    if n == 0:
        return 0.0, 1.0
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / (1 + z * z / n)
    return max(centre - half, 0.0), min(centre + half, 1.0)


def share(p: float, n: int) -> str:
    """Return a share with its Wilson interval over `n` lines: '71.4 % [54.9, 83.7]'."""
    low, high = wilson(p, n)
    return f'{p:.1%} [{100 * low:.1f}, {100 * high:.1f}]'
