"""Geometry of the RViz markers of a refined skeleton, as plain arrays (the node builds messages).

Undetected joints (confidence 0: OpenPose writes zeros) and every bone touching one are left out,
so nothing is ever drawn at the origin (ros_openpose users filed issues about exactly that).
"""
import zlib
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import UNKNOWN
from avar_ros.core.skeleton.body25 import BODY_25, SkeletonLayout

# Direction of "up" in the skeleton's frame: '-y' in a camera optical frame (x right, y down,
# z forward; OpenPose 3D and the synthetic data), '+z' in a robot base or map frame (REP 103).
UP_AXES = {'+x': (1, 0, 0), '-x': (-1, 0, 0), '+y': (0, 1, 0), '-y': (0, -1, 0),
           '+z': (0, 0, 1), '-z': (0, 0, -1)}
HEAD_JOINTS = ('Nose', 'REye', 'LEye', 'REar', 'LEar', 'Neck')
# Colour of each activity by its place in the class list (matplotlib's tab10 with its grey
# replaced, so that grey means no activity; RGB in [0, 1]).
PALETTE = ((0.12, 0.47, 0.71), (1.00, 0.50, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16),
           (0.58, 0.40, 0.74), (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.74, 0.74, 0.13),
           (0.09, 0.75, 0.81), (0.00, 0.30, 0.45))
NO_ACTIVITY_COLOUR = (0.75, 0.75, 0.75)  # no answer yet, or 'unknown'


@dataclass(frozen=True)
class SkeletonDrawing:
    """What to draw of one skeleton, in the skeleton's frame (metres).

    Attributes:
        joints: (J, 3) positions of the detected joints (SPHERE_LIST points).
        bones: (2B, 3) start and end of every bone whose two joints are detected (LINE_LIST).
        text_anchor: (3,) where the activity text goes: above the head.
    """

    joints: np.ndarray
    bones: np.ndarray
    text_anchor: np.ndarray


def skeleton_drawing(joints: np.ndarray, scale: float = 1.0, up: str = '-y',
                     text_offset: float = 0.3,
                     layout: SkeletonLayout = BODY_25) -> Optional[SkeletonDrawing]:
    """Return the drawing of a (25, 4) skeleton, or None when no joint is detected.

    Args:
        joints: (K, 4) x, y, z, confidence in the layout's order; confidence <= 0 = undetected.
        scale: metres per input unit (1 for 3D skeletons in metres; metres per pixel for 2D).
        up: key of UP_AXES: the frame's up direction.
        text_offset: metres from the head (mean of the detected head joints) to the text.
        layout: keypoint layout (bones and joint names).

    Raises:
        ValueError: wrong shape, non-finite values, or an unknown `up`.
    """
    joints = np.asarray(joints, np.float64)
    if joints.shape != (layout.num_joints, 4):
        raise ValueError(f'skeleton of shape {joints.shape}, expected ({layout.num_joints}, 4)')
    if not np.all(np.isfinite(joints)):
        raise ValueError('NaN or infinite keypoint')
    if up not in UP_AXES:
        raise ValueError(f'up must be one of {list(UP_AXES)}, got {up!r}')
    detected = joints[:, 3] > 0.0
    if not detected.any():
        return None
    points = joints[:, :3] * scale
    bones = layout.bone_array()
    kept = bones[detected[bones[:, 0]] & detected[bones[:, 1]]]
    index = layout.joint_index
    head = [index[name] for name in HEAD_JOINTS if detected[index[name]]]
    base = points[head].mean(axis=0) if head else points[detected].mean(axis=0)
    return SkeletonDrawing(joints=points[detected], bones=points[kept.reshape(-1)],
                           text_anchor=base + text_offset * np.asarray(UP_AXES[up], np.float64))


def activity_text(label: str, confidence: float) -> str:
    """Return the text above the head: 'stir 0.82', or 'unknown' for a rejected answer."""
    return UNKNOWN if label == UNKNOWN else f'{label} {confidence:.2f}'


def activity_colour(label: Optional[str], labels: Sequence[str]) -> Tuple[float, float, float]:
    """Return the RGB colour of `label`: by its place in `labels`, by a stable hash otherwise.

    None (no answer yet) and 'unknown' are grey.
    """
    if label is None or label == UNKNOWN:
        return NO_ACTIVITY_COLOUR
    labels = list(labels)
    slot = labels.index(label) if label in labels else zlib.crc32(label.encode())
    return PALETTE[slot % len(PALETTE)]
