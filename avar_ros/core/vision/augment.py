"""On-the-fly augmentation of resampled training windows (fresh draws every epoch).

Applied to (W, T, 25, 4) windows in the camera frame, before the body frame:
- mirror: x -> -x with the BODY_25 left/right joint swap (left-handed people do the same
  activities);
- rigid rotation: about the vertical (3D; the facing turn of `features.body_frame` undoes most of
  it, what stays is its estimation error), a camera tilt (3D, about x) or roll (2D, in the image);
- anisotropic scale (camera aspect, build); isotropic scale and translation need no augmentation:
  the body frame divides by the body size and subtracts the centre;
- joint dropout: a joint undetected for the whole window (a missed wrist, an ear);
- limb dropout: a limb's outer joints undetected for the whole window, from the elbow or the
  wrist, the knee or the ankle on (a hand out of the image or behind the body, legs behind a
  table): real pose estimators lose joints in chains, not one by one.
Playback speed is augmented when the windows are cut (`train.clip_windows`): a window of
speed x duration seconds is played back as one of the model's duration.
"""
from dataclasses import dataclass

import numpy as np

from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX

MIRROR = np.asarray(BODY_25.mirror_index)
# Each limb's joints from the body outwards; a dropped limb loses them from one of the first
# two on (elbow or wrist, knee or ankle).
LIMBS = tuple(tuple(JOINT_INDEX[side + name] for name in chain) for side in 'RL' for chain in (
    ('Elbow', 'Wrist'), ('Knee', 'Ankle', 'Heel', 'BigToe', 'SmallToe')))


@dataclass
class Augmentation:
    """Strength of each augmentation (angles in radians)."""

    mirror: float = 0.5          # probability
    yaw: float = 0.6             # 3D: uniform in +-yaw about the vertical
    tilt: float = 0.15           # 3D: camera tilt about x; 2D: roll in the image plane
    scale: float = 0.1           # per-axis factor uniform in 1 +- scale
    joint_dropout: float = 0.05  # probability per joint and window
    limb_dropout: float = 0.0    # probability per limb and window


def _rotation(axis: int, angle: np.ndarray) -> np.ndarray:
    """Return (W, 3, 3) rotations about coordinate axis 0 (x), 1 (y) or 2 (z)."""
    cos, sin = np.cos(angle), np.sin(angle)
    out = np.tile(np.eye(3), (len(angle), 1, 1))
    a, b = [(1, 2), (0, 2), (0, 1)][axis]
    out[:, a, a], out[:, a, b], out[:, b, a], out[:, b, b] = cos, -sin, sin, cos
    return out


def augment(joints: np.ndarray, is_3d: bool, rng: np.random.Generator,
            options: Augmentation = Augmentation()) -> np.ndarray:
    """Return augmented copies of (W, T, 25, 4) windows (the input is not changed)."""
    joints = np.array(joints, np.float32)
    count = len(joints)
    flip = rng.uniform(size=count) < options.mirror
    joints[flip] = joints[flip][:, :, MIRROR]
    joints[flip, ..., 0] *= -1.0
    if is_3d:
        rotation = (_rotation(1, rng.uniform(-options.yaw, options.yaw, count))
                    @ _rotation(0, rng.uniform(-options.tilt, options.tilt, count)))
    else:
        rotation = _rotation(2, rng.uniform(-options.tilt, options.tilt, count))
    rotation = rotation * rng.uniform(1 - options.scale, 1 + options.scale, (count, 3, 1))
    present = (joints[..., 3].max(1) > 0)[:, None, :, None]  # joints seen in the window
    centre = (joints[..., :3] * present).sum((1, 2)) / np.maximum(
        present.sum((1, 2)) * joints.shape[1], 1)
    moved = np.einsum('wij,wtkj->wtki', rotation.astype(np.float32),
                      joints[..., :3] - centre[:, None, None])
    joints[..., :3] = np.where(present, moved + centre[:, None, None], joints[..., :3])
    dropped = rng.uniform(size=(count, 1, joints.shape[2])) < options.joint_dropout
    if options.limb_dropout > 0:
        for limb in LIMBS:
            lost = rng.uniform(size=count) < options.limb_dropout
            first = rng.integers(0, 2, size=count)
            for depth, joint in enumerate(limb):
                dropped[:, 0, joint] |= lost & (first <= depth)
    joints[..., 3] = np.where(dropped, 0.0, joints[..., 3])
    joints[..., :3] = np.where(dropped[..., None], 0.0, joints[..., :3])
    return joints
