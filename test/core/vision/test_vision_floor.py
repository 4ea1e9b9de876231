"""Floor: the committed default model on freshly generated SYNTHETIC performers.

Seed 7301 is used nowhere else, so that a later change cannot silently lose what the body-frame
model gained.
"""
from pathlib import Path

import numpy as np
import pytest

from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.window import SlidingWindows

MODEL = Path(__file__).resolve().parents[3] / 'models' / 'vision_default.npz'
FLOOR_SEED = 7301
CLIPS_PER_CLASS = 12
# Measured on the committed model: 95.8 % of these 215 windows, weakest class stir 90.0 % (27 of
# 30), wipe 90.6 % (29 of 32); 97.5 % on 40 fresh clips per class of seed 999, weakest peel and
# stir 95.0 % (`avar data generate --clips-per-class 40 --seed 999`, `avar evaluate vision --split
# all`). The same protocol on eight other seeds: 93.2-99.6 % (docs/vision.md). The floor.
MIN_WINDOW_ACCURACY = 0.93
MIN_CLASS_ACCURACY = 0.85


@pytest.fixture(scope='module')
def per_class_accuracy():
    classifier = VisionClassifier.load(MODEL)
    model = classifier.model
    rng = np.random.default_rng(FLOOR_SEED)
    out = {}
    for label in model.classes:
        windows = []
        for _ in range(CLIPS_PER_CLASS):
            clip = generate_clip(label, int(rng.integers(2 ** 31)),
                                 fps=float(rng.choice([15.0, 30.0])), duration=4.0)
            stamps, joints = PoseRefiner().refine_sequence(clip)
            cutter = SlidingWindows(model.window_duration, model.window_duration / 2)
            windows += [(w.stamps, w.joints) for w in cutter.windows(stamps, joints)
                        if w.skip_reason is None]
        predicted = classifier.probabilities(windows).argmax(1)
        out[label] = (int(np.sum(predicted == model.classes.index(label))), len(windows))
    return out


def test_default_model_holds_its_level_on_fresh_performers(per_class_accuracy):
    correct = sum(c for c, _ in per_class_accuracy.values())
    total = sum(n for _, n in per_class_accuracy.values())
    assert correct / total >= MIN_WINDOW_ACCURACY, per_class_accuracy


def test_every_class_holds_its_level(per_class_accuracy):
    for label, (correct, total) in per_class_accuracy.items():
        assert correct / total >= MIN_CLASS_ACCURACY, (label, per_class_accuracy)
