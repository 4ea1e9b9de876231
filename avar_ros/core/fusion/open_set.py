"""The fusion's open-set rule and class-set changes (docs/fusion.md, "Unknown activities").

Vision answers 'unknown' when its window is none of the known motions (its open-set score). The
fused answer is then 'unknown' too, unless speech named an activity around the window: a person
who says "I'm cutting the onions" is taken at their word even when the motion looks unfamiliar
(the fused distribution, which then carries the audio evidence, decides). Speech that named no
activity never reaches the fusion (audio 'unknown' results are dropped), so it cannot rescue a
vision 'unknown'.
"""
from typing import Sequence

import numpy as np

from avar_ros.core.activities import Prediction, UNKNOWN
from avar_ros.core.fusion.model import FusionModel


def open_set_answer(fused: Prediction, vision_label: str, used_audio: bool) -> Prediction:
    """Return `fused`, answered 'unknown' when vision said so and no speech named an activity."""
    if vision_label != UNKNOWN or used_audio:
        return fused
    return Prediction(fused.labels, fused.probabilities, UNKNOWN, fused.confidence)


def follow_classes(model: FusionModel, labels: Sequence[str]) -> FusionModel:
    """Return `model` over `labels`: known classes keep their weights, new ones get 1 (untrained).

    Raises:
        ValueError: empty or repeated labels.
    """
    old = {label: i for i, label in enumerate(model.labels)}
    w_audio = np.array([model.w_audio[old[k]] if k in old else 1.0 for k in labels])
    w_vision = np.array([model.w_vision[old[k]] if k in old else 1.0 for k in labels])
    added = [k for k in labels if k not in old]
    info = dict(model.info, untrained_classes=sorted(set(model.info.get(
        'untrained_classes', [])) | set(added)))
    return FusionModel(labels, w_audio, w_vision, model.audio_temperature, info)
