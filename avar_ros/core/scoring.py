"""Scoring a pipeline run against ground truth: window labels, accuracy and latency statistics."""
from collections import Counter
from typing import Dict, Sequence

import numpy as np

from avar_ros.core.data.sequence import NO_LABEL


def window_truth(stamps: np.ndarray, labels: Sequence[str], start: int, end: int) -> str:
    """Majority ground-truth label of the frames stamped in [start, end] (NO_LABEL if none).

    Args:
        stamps: (F,) frame stamps, increasing, in the unit of start and end (int ns).
        labels: F per-frame ground-truth labels.
        start: first stamp of the window.
        end: last stamp of the window.
    """
    lo, hi = np.searchsorted(stamps, start, 'left'), np.searchsorted(stamps, end, 'right')
    if hi <= lo:
        return NO_LABEL
    return Counter(labels[lo:hi]).most_common(1)[0][0]


def accuracy(predicted: Sequence[str], truth: Sequence[str]) -> float:
    """Share of answers equal to the truth, over the windows whose truth is an activity."""
    pairs = [(p, t) for p, t in zip(predicted, truth) if t != NO_LABEL]
    return float(np.mean([p == t for p, t in pairs])) if pairs else float('nan')


def latency_summary(seconds: Sequence[float]) -> Dict[str, float]:
    """Median, p99 and max of latencies given in seconds, returned in milliseconds."""
    ms = np.asarray(seconds, dtype=np.float64) * 1e3
    if ms.size == 0:
        return {'median_ms': float('nan'), 'p99_ms': float('nan'), 'max_ms': float('nan')}
    return {'median_ms': float(np.median(ms)), 'p99_ms': float(np.percentile(ms, 99)),
            'max_ms': float(ms.max())}
