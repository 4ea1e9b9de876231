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


def body_centre(skeleton: np.ndarray) -> Optional[np.ndarray]:
    """Mean position of the detected centre joints (Neck, MidHip), or of all detected joints."""
    detected = skeleton[:, 3] > 0
    centre = np.asarray(BODY_25.centre)
    use = centre[detected[centre]] if detected[centre].any() else np.flatnonzero(detected)
    return skeleton[use, :3].mean(axis=0) if len(use) else None


def body_scale(skeleton: np.ndarray) -> float:
    """Neck-MidHip distance (torso length), the unit of the continuity radius; 0 if unknown."""
    neck, hip = BODY_25.centre
    if skeleton[neck, 3] > 0 and skeleton[hip, 3] > 0:
        return float(np.linalg.norm(skeleton[neck, :3] - skeleton[hip, :3]))
    return 0.0


def select_robust(skeletons: np.ndarray, person_ids: np.ndarray, min_joints: int,
                  previous: Optional[np.ndarray], previous_id: int,
                  continuity_radius: float,
                  continuity_margin: float) -> Tuple[Optional[int], bool]:
    """Index of the real person, preferring continuity with the previously selected one.

    The best `detected_quality` wins, unless the candidate that continues the previous selection
    (same known person_id, or centre within `continuity_radius` torso lengths of the previous
    centre) scores at least `continuity_margin` x the best; then that candidate is kept.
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
    centre, scale = body_centre(previous), body_scale(previous)
    if centre is None or scale <= 0:
        return None
    distances = []
    for i in candidates:
        c = body_centre(skeletons[i])
        distances.append(np.inf if c is None else float(np.linalg.norm(c - centre)) / scale)
    nearest = int(np.argmin(distances))
    return int(candidates[nearest]) if distances[nearest] <= radius else None
