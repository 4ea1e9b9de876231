"""Activity classes: the class list from configuration, and the prediction every model returns."""
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence, Tuple

import numpy as np
import yaml

from avar_ros.core.share import share_path

UNKNOWN = 'unknown'  # label of a rejected answer (none of the known activities)


@dataclass(frozen=True)
class ActivityClass:
    """One activity: its label, the verb that names it, optional synonyms, tools and objects."""

    label: str
    verb: str
    synonyms: Tuple[str, ...] = ()
    tools: Tuple[str, ...] = ()  # nouns of its common tools ("rolling pin"): speech cues
    objects: Tuple[str, ...] = ()  # nouns of the things it works on ("dough")


def load_activities(path=None) -> Tuple[ActivityClass, ...]:
    """Read the class list from an activities YAML file.

    Format: `activities: [{label, verb, synonyms, tools, objects}]`; all but label optional.

    Raises:
        ValueError: the file is missing, malformed, or repeats a label.
    """
    path = Path(path) if path else share_path('config', 'activities.yaml')
    try:
        entries = yaml.safe_load(path.read_text())['activities']
        classes = tuple(ActivityClass(label=str(e['label']), verb=str(e.get('verb', e['label'])),
                                      **{key: tuple(str(s) for s in e.get(key, ()))
                                         for key in ('synonyms', 'tools', 'objects')})
                        for e in entries)
    except (OSError, yaml.YAMLError, KeyError, TypeError) as err:
        raise ValueError(f'{path}: not a valid activities file ({err})') from None
    labels = [c.label for c in classes]
    if len(set(labels)) != len(labels) or not labels:
        raise ValueError(f'{path}: labels must be unique and non-empty, got {labels}')
    return classes


@dataclass(frozen=True)
class Prediction:
    """A probability vector over named classes, its answer and confidence."""

    labels: Tuple[str, ...]
    probabilities: np.ndarray
    label: str
    confidence: float

    @classmethod
    def from_probabilities(cls, labels: Sequence[str], probabilities,
                           reject_below: float = 0.0) -> 'Prediction':
        """Answer the argmax, or UNKNOWN when its probability is below `reject_below`."""
        p = np.asarray(probabilities, dtype=np.float64)
        best = int(np.argmax(p))
        confidence = float(p[best])
        label = labels[best] if confidence >= reject_below else UNKNOWN
        return cls(tuple(labels), p, label, confidence)
