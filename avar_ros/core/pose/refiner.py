"""Pose refiner: validation, person selection and smoothing of one pose-estimator stream."""
from collections import Counter
from typing import Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.pose.selection import (detected_quality, SELECTIONS, select_robust,
                                          select_thesis)
from avar_ros.core.pose.smoothing import SkeletonSmoother
from avar_ros.core.pose.validation import sanitise_detections
from avar_ros.core.skeleton.body25 import LAYOUTS, NUM_JOINTS


class PoseRefiner:
    """Turns every frame's detections into the one refined skeleton of the tracked person.

    `counters` counts frames in, refined frames out, and every rejection or repair by reason;
    `last_rejection` says why the last frame gave no output (None when it gave one);
    `last_repairs` counts what `sanitise_detections` repaired or dropped in it.
    """

    def __init__(self, selection: str = 'robust', smoothing_duration: float = 0.15,
                 min_joints: int = 8,
                 continuity_radius: float = 1.0, continuity_margin: float = 0.5,
                 max_skeletons: int = 64, max_gap: float = 1.0):
        """Configure the refiner.

        Args:
            selection: 'robust' (default) or 'thesis' (highest minimum confidence, Algorithm 2).
            smoothing_duration: seconds of the smoothing window (Algorithm 3).
            min_joints: detected joints a skeleton needs to be a candidate ('robust').
            continuity_radius: in body sizes (RMS joint spread): how far the tracked person's
                centre may move per frame.
            continuity_margin: the tracked person is kept while scoring >= margin x the best.
            max_skeletons: frames with more detections are rejected as malformed.
            max_gap: seconds without the followed person after which smoothing and tracking
                restart.
        """
        if selection not in SELECTIONS:
            raise ValueError(f'selection must be one of {list(SELECTIONS)}, got {selection!r}')
        self.selection = selection
        self.min_joints = min_joints
        self.continuity_radius = continuity_radius
        self.continuity_margin = continuity_margin
        self.max_skeletons = max_skeletons
        self.max_gap = max_gap
        self.smoother = SkeletonSmoother(smoothing_duration)
        self.counters = Counter()
        self.last_rejection: Optional[str] = None
        self.last_repairs = Counter()
        self._last_stamp: Optional[float] = None
        self._previous: Optional[np.ndarray] = None
        self._previous_id = -1
        self._previous_score = 0.0
        self._followed_stamp = -np.inf
        self.last_person_id = -1

    def process(self, stamp: float, detections: Sequence[np.ndarray],
                person_ids: Optional[Sequence[int]] = None,
                model: str = 'BODY_25') -> Optional[np.ndarray]:
        """Refine one frame.

        Args:
            stamp: frame capture time in seconds; must increase from frame to frame.
            detections: S arrays (K, 4) of x, y, z, confidence, or one (S, 25, 4) array.
            person_ids: S ids from the pose estimator (-1 = unknown), or None.
            model: keypoint layout name of the frame.

        Returns:
            The smoothed (25, 4) skeleton of the tracked person, or None (see `last_rejection`).
        """
        self.counters['frames_in'] += 1
        self.last_rejection = None
        self.last_repairs = Counter()
        reason = self._frame_rejection(stamp, detections, model)
        if reason:
            return self._reject(reason)
        ids = [-1] * len(detections) if person_ids is None else list(person_ids)
        skeletons, ids, repairs = sanitise_detections(detections, ids)
        self.counters.update(repairs)
        self.last_repairs = repairs
        if len(skeletons) == 0:
            return self._reject('wrong_joint_count' if repairs['wrong_joint_count']
                                else 'no_skeleton')
        if stamp - self._followed_stamp > self.max_gap:
            self._forget_person()
        self._last_stamp = stamp
        index = self._select(skeletons, ids)
        if index is None:
            return self._reject(self.last_rejection)
        self._followed_stamp = stamp
        self._previous, self._previous_id = skeletons[index], int(ids[index])
        self.last_person_id = self._previous_id
        self.counters['frames_out'] += 1
        return self.smoother.push(stamp, self._previous)

    def refine_sequence(self, sequence: SkeletonSequence) -> Tuple[np.ndarray, np.ndarray]:
        """Refine a whole recording, as the pose_refiner node does frame by frame.

        Returns:
            (F',) stamps in seconds and (F', 25, 4) refined skeletons of the frames with output.
        """
        stamps, joints = [], []
        for stamp, frame, ids in zip(sequence.stamps, sequence.frames, sequence.person_ids):
            out = self.process(float(stamp), frame, ids)
            if out is not None:
                stamps.append(stamp)
                joints.append(out)
        return (np.asarray(stamps, np.float64),
                np.asarray(joints, np.float32).reshape(-1, NUM_JOINTS, 4))

    def _frame_rejection(self, stamp, detections, model) -> Optional[str]:
        if model not in LAYOUTS:
            return 'unknown_model'
        if not np.isfinite(stamp):
            return 'non_finite_stamp'
        if self._last_stamp is not None and stamp <= self._last_stamp:
            return 'stamp_not_increasing'
        if len(detections) > self.max_skeletons:
            return 'too_many_skeletons'
        return None

    def _select(self, skeletons: np.ndarray, ids: np.ndarray) -> Optional[int]:
        """Index of the person to follow, or None (see `last_rejection`).

        In 'robust' mode a newcomer replaces the followed person only when it scores at least
        `continuity_margin` x what the followed person last scored (after `max_gap` s without
        the followed person anyone qualifies); a change of person restarts the smoothing window.
        """
        if self.selection == 'thesis':
            return select_thesis(skeletons)
        index, continues = select_robust(
            skeletons, ids, self.min_joints, self._previous, self._previous_id,
            self.continuity_radius, self.continuity_margin)
        if index is None:
            self.last_rejection = 'no_qualifying_skeleton'
            return None
        score = float(detected_quality(skeletons[index:index + 1], self.min_joints)[0])
        if self._previous is not None and not continues:
            if score < self.continuity_margin * self._previous_score:
                self.last_rejection = 'followed_person_lost'
                return None
            self.counters['person_switches'] += 1
            self._forget_person()
        self._previous_score = score
        return index

    def _forget_person(self) -> None:
        self._previous, self._previous_id = None, -1
        self.smoother.reset()

    def _reject(self, reason: str) -> None:
        self.counters[reason] += 1
        self.last_rejection = reason
        return None
