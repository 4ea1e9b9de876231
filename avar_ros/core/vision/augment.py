"""On-the-fly augmentation of resampled training windows (fresh draws every epoch).

Applied to (W, T, 25, 4) windows in the camera frame, before the body frame:
- mirror: x -> -x with the BODY_25 left/right joint swap (left-handed people do the same
  activities);
- rigid rotation: about the vertical (3D; the facing turn of `features.body_frame` undoes most of
  it, what stays is its estimation error), a camera tilt (3D, about x) or roll (2D, in the image);
- anisotropic scale (camera aspect, build); isotropic scale and translation need no augmentation:
  the body frame divides by the body size and subtracts the centre;
- joint dropout: a joint undetected for the whole window (legs behind a table, a missed wrist).
Playback speed is augmented when the windows are cut (`train.clip_windows`): a window of
speed x duration seconds is played back as one of the model's duration.
"""
from dataclasses import dataclass

import numpy as np

from avar_ros.core.skeleton.body25 import BODY_25

MIRROR = np.asarray(BODY_25.mirror_index)


@dataclass
class Augmentation:
    """Strength of each augmentation (angles in radians)."""

    mirror: float = 0.5          # probability
    yaw: float = 0.6             # 3D: uniform in +-yaw about the vertical
    tilt: float = 0.15           # 3D: camera tilt about x; 2D: roll in the image plane
    scale: float = 0.1           # per-axis factor uniform in 1 +- scale
    joint_dropout: float = 0.05  # probability per joint and window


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
    joints[..., 3] = np.where(dropped, 0.0, joints[..., 3])
    joints[..., :3] = np.where(dropped[..., None], 0.0, joints[..., :3])
    return joints
