"""Sanitising one frame of pose-estimator output before selection (bad input never propagates)."""
from collections import Counter
from typing import Sequence, Tuple

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS


def sanitise_detections(detections: Sequence[np.ndarray],
                        person_ids: Sequence[int]) -> Tuple[np.ndarray, np.ndarray, Counter]:
    """Drop malformed skeletons and blank out invalid joints, keeping everything that is good.

    Args:
        detections: S arrays of shape (K_i, 4): x, y, z, confidence per joint.
        person_ids: S ids (-1 = unknown).

    Returns:
        (S', 25, 4) float32 skeletons, (S',) int32 ids, and a Counter of what was repaired:
        `wrong_joint_count` (skeleton dropped), `non_finite_joint`, `negative_confidence` (joint
        set to undetected: zeros), `confidence_above_one` (clipped to 1).
    """
    issues = Counter()
    kept, ids = [], []
    for joints, pid in zip(detections, person_ids):
        joints = np.asarray(joints, dtype=np.float32)
        if joints.ndim != 2 or joints.shape != (NUM_JOINTS, 4):
            issues['wrong_joint_count'] += 1
            continue
        kept.append(joints)
        ids.append(pid)
    if not kept:
        return np.zeros((0, NUM_JOINTS, 4), np.float32), np.zeros(0, np.int32), issues
    out = np.stack(kept).copy()
    non_finite = ~np.isfinite(out).all(axis=2)
    negative = ~non_finite & (out[..., 3] < 0)
    above_one = ~non_finite & (out[..., 3] > 1)
    issues['non_finite_joint'] += int(non_finite.sum())
    issues['negative_confidence'] += int(negative.sum())
    issues['confidence_above_one'] += int(above_one.sum())
    out[non_finite | negative] = 0.0
    out[..., 3] = np.minimum(out[..., 3], 1.0)
    return out, np.asarray(ids, dtype=np.int32), +issues
