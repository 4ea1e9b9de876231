"""The OpenPose BODY_25 layout: the one table every joint lookup of the package derives from.

Reference: OpenPose doc/02_output.md, "Pose Output Format (BODY_25)".
"""
from dataclasses import dataclass
from typing import Dict, Tuple

import numpy as np


@dataclass(frozen=True)
class SkeletonLayout:
    """Joint names, bones and body centre of one keypoint layout."""

    name: str
    joints: Tuple[str, ...]
    bones: Tuple[Tuple[int, int], ...]
    centre: Tuple[int, ...]  # joints whose mean is the body's central axis point

    @property
    def num_joints(self) -> int:
        """Number of joints of the layout."""
        return len(self.joints)

    @property
    def joint_index(self) -> Dict[str, int]:
        """Map joint name -> index."""
        return {name: i for i, name in enumerate(self.joints)}

    @property
    def mirror_index(self) -> Tuple[int, ...]:
        """Joint index of each joint's mirror image: the R/L name prefix swapped, others fixed."""
        swap = {'R': 'L', 'L': 'R'}
        index = self.joint_index
        return tuple(index.get(swap.get(n[0], '') + n[1:], i) if n[:1] in swap and n[1:2].isupper()
                     else i for i, n in enumerate(self.joints))

    def bone_array(self) -> np.ndarray:
        """Bones as an int array of shape (num_bones, 2)."""
        return np.asarray(self.bones, dtype=np.int64)


BODY_25 = SkeletonLayout(
    name='BODY_25',
    joints=(
        'Nose', 'Neck', 'RShoulder', 'RElbow', 'RWrist', 'LShoulder', 'LElbow', 'LWrist',
        'MidHip', 'RHip', 'RKnee', 'RAnkle', 'LHip', 'LKnee', 'LAnkle', 'REye', 'LEye', 'REar',
        'LEar', 'LBigToe', 'LSmallToe', 'LHeel', 'RBigToe', 'RSmallToe', 'RHeel',
    ),
    bones=(
        (1, 8), (1, 2), (1, 5), (2, 3), (3, 4), (5, 6), (6, 7), (8, 9), (9, 10), (10, 11),
        (8, 12), (12, 13), (13, 14), (1, 0), (0, 15), (15, 17), (0, 16), (16, 18), (14, 19),
        (19, 20), (14, 21), (11, 22), (22, 23), (11, 24),
    ),
    centre=(1, 8),  # Neck and MidHip
)

LAYOUTS: Dict[str, SkeletonLayout] = {BODY_25.name: BODY_25}

NUM_JOINTS = BODY_25.num_joints
JOINT_INDEX = BODY_25.joint_index


def get_layout(name: str) -> SkeletonLayout:
    """Return the layout called `name`.

    Raises:
        ValueError: the name is not a known layout.
    """
    try:
        return LAYOUTS[name]
    except KeyError:
        raise ValueError(
            f'unknown skeleton model {name!r}; known: {sorted(LAYOUTS)}') from None
