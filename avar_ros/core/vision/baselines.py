"""Simple baselines beside the learnt vision models, trained on the same split.

A window becomes a fixed vector of summary statistics of its body-frame node features
(`features.node_features`, the graph network's input): per joint and feature, the mean, standard
deviation and range over the window's steps. A logistic regression (standardised inputs) and a
random forest classify these vectors. They see the training split's windows (speed variants
included) but none of the on-the-fly augmentation.
"""
from typing import Dict, Sequence

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.features import node_features

BASELINES = ('logistic regression', 'random forest')


def summary_features(stamps: np.ndarray, joints: np.ndarray, is_3d: bool) -> np.ndarray:
    """Return (W, 3 * 25 * F) summary statistics of resampled windows (F node features).

    Layout: all means, then all standard deviations, then all ranges; each block joint-major
    (joint j, feature k at j * F + k).

    Args:
        stamps: (W, T) seconds.
        joints: (W, T, 25, 4) resampled windows (metres or pixels).
        is_3d: whether the skeletons are metric 3D.
    """
    features = node_features(stamps, joints, is_3d)
    w, n, c = features.shape
    grid = features.reshape(w, n // NUM_JOINTS, NUM_JOINTS, c).astype(np.float64)
    parts = [grid.mean(1), grid.std(1), grid.max(1) - grid.min(1)]
    return np.concatenate([p.reshape(w, -1) for p in parts], 1).astype(np.float32)


def make_baseline(name: str, seed: int):
    """Return an unfitted scikit-learn classifier for a name of `BASELINES`."""
    from sklearn.ensemble import RandomForestClassifier
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    if name == 'logistic regression':
        return make_pipeline(StandardScaler(), LogisticRegression(C=1.0, max_iter=2000))
    if name == 'random forest':
        return RandomForestClassifier(n_estimators=100, random_state=seed, n_jobs=1)
    raise ValueError(f'unknown baseline {name!r}; known: {list(BASELINES)}')


def fit_baselines(x: np.ndarray, y: np.ndarray, seed: int,
                  names: Sequence[str] = BASELINES) -> Dict[str, object]:
    """Fit each baseline on (W, F) summary features and (W,) class indices."""
    return {name: make_baseline(name, seed).fit(x, y) for name in names}


def baseline_probabilities(model, x: np.ndarray, num_classes: int) -> np.ndarray:
    """Return (W, num_classes) probabilities (0 for classes absent from its training windows)."""
    out = np.zeros((len(x), num_classes))
    out[:, model.classes_] = model.predict_proba(x)
    return out
