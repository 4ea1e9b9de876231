"""Choosing the one real person among all detections of a frame (thesis Algorithm 2 and better)."""
from typing import Optional, Tuple

import numpy as np

from avar_ros.core.skeleton.body25 import BODY_25

SELECTIONS = ('thesis', 'robust')


def select_thesis(skeletons: np.ndarray) -> int:
    """Index of the skeleton whose minimum joint confidence is highest (thesis Algorithm 2).

    The printed pseudo-code never updates its running minimum and returns a joint; this is its
    intent.
    Ties (e.g. every skeleton has an undetected joint, minimum 0) go to the higher mean confidence,
    then to the lower index, so the answer is deterministic.

    Args:
        skeletons: (S, 25, 4) with S >= 1.
    """
    confidence = skeletons[..., 3]
    keys = (-np.arange(len(skeletons)), confidence.mean(axis=1), confidence.min(axis=1))
    return int(np.lexsort(keys)[-1])


def detected_quality(skeletons: np.ndarray, min_joints: int) -> np.ndarray:
    """Score per skeleton: min confidence over its detected joints x the fraction detected.

    Undetected joints (confidence 0, e.g. feet behind a kitchen table) do not zero the score, as
    they do in the thesis rule; a ghost with a few, or very unsure, joints scores low. Skeletons
    with fewer than `min_joints` detected joints score 0.

    Returns:
        (S,) float scores in [0, 1].
    """
    confidence = skeletons[..., 3]
    detected = confidence > 0
    count = detected.sum(axis=1)
    min_detected = np.where(detected, confidence, np.inf).min(axis=1)
    score = np.where(count > 0, min_detected, 0.0) * count / BODY_25.num_joints
    return np.where(count >= min_joints, score, 0.0)


def body_size(skeleton: np.ndarray) -> float:
    """RMS distance of the detected joints from their mean: the unit of the continuity radius.

    Always defined with two or more detected joints, unlike the torso length (MidHip is often
    hidden by the table); 0 when fewer are detected.
    """
    points = skeleton[skeleton[:, 3] > 0, :3]
    if len(points) < 2:
        return 0.0
    return float(np.sqrt(((points - points.mean(axis=0)) ** 2).sum(axis=1).mean()))


def select_robust(skeletons: np.ndarray, person_ids: np.ndarray, min_joints: int,
                  previous: Optional[np.ndarray], previous_id: int,
                  continuity_radius: float,
                  continuity_margin: float) -> Tuple[Optional[int], bool]:
    """Index of the real person, preferring continuity with the previously selected one.

    The best `detected_quality` wins, unless the candidate that continues the previous selection
    (same known person_id, or joints within `continuity_radius` body sizes of the previous
    ones) scores at least `continuity_margin` x the best; then that candidate is kept.
    Ties go to more detected joints, then to the lower index.

    Returns:
        (index or None when no skeleton qualifies, whether it continues the previous selection).
    """
    score = detected_quality(skeletons, min_joints)
    if not (score > 0).any():
        return None, False
    count = (skeletons[..., 3] > 0).sum(axis=1)
    best = int(np.lexsort((-np.arange(len(score)), count, score))[-1])
    follow = _continuing(skeletons, person_ids, score, previous, previous_id, continuity_radius)
    if follow is not None and score[follow] >= continuity_margin * score[best]:
        return follow, True
    return best, False


def _continuing(skeletons, person_ids, score, previous, previous_id, radius) -> Optional[int]:
    """The qualifying candidate that continues the previous selection, if any."""
    if previous is None:
        return None
    candidates = np.flatnonzero(score > 0)
    if previous_id >= 0:
        same = [i for i in candidates if person_ids[i] == previous_id]
        if same:
            return int(same[0])
    scale = body_size(previous)
    if scale <= 0:
        return None
    distances = [joint_distance(skeletons[i], previous) / scale for i in candidates]
    nearest = int(np.argmin(distances))
    return int(candidates[nearest]) if distances[nearest] <= radius else None


def joint_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Median distance between the joints detected in both skeletons (inf if fewer than 3).

    Comparing the same joints keeps the distance small for one person whose hand is hidden in
    one frame and back in the next, where the centres of all detected joints would jump.
    """
    common = (a[:, 3] > 0) & (b[:, 3] > 0)
    if common.sum() < 3:
        return float('inf')
    return float(np.median(np.linalg.norm(a[common, :3] - b[common, :3], axis=1)))
