"""Window features: anti-aliased resampling and the body frame (SPEC 3 "Graph of one window").

Everything is defined in seconds and body sizes, so 15 and 30 fps, metres and pixels, near and far,
tall and short give the same features:

- `resample`: each joint is interpolated over the frames where it was detected onto a fine even
  grid (OVERSAMPLING points per output step).
- `body_frame`: positions relative to the body centre (mean of Neck and MidHip, chosen once per
  window from the joints present in it, so the centre never switches joints), divided by the body
  size (Neck-MidHip distance), and in 3D turned about the vertical only, to the direction the
  shoulders and hips face. Gravity stays: the camera's y axis points down in the 2D image and in
  the 3D optical frame alike, and a turn about it keeps standing and bending apart.
- `node_features`: per node the position, RMS velocity and RMS acceleration (relative to the
  body), computed on the fine grid and low-passed with a Gaussian whose width follows the output
  step onto `n_frames` even steps (no aliasing of fast motions into slow ones, and their energy
  and frequency kept), in body sizes, per second and per second squared.
"""
from functools import lru_cache
from typing import Tuple

import numpy as np

from avar_ros.core.skeleton.body25 import JOINT_INDEX, NUM_JOINTS
from avar_ros.core.vision.graph import NUM_NODE_FEATURES

OVERSAMPLING = 4       # fine-grid points per output step before the low-pass
SIGMA_STEPS = 0.6      # Gaussian width in output steps: gain 0.17 at the output Nyquist rate
NECK, MID_HIP = JOINT_INDEX['Neck'], JOINT_INDEX['MidHip']
PAIRS = ((JOINT_INDEX['RShoulder'], JOINT_INDEX['LShoulder']),
         (JOINT_INDEX['RHip'], JOINT_INDEX['LHip']))


def stamp_seconds(stamps: np.ndarray) -> np.ndarray:
    """Return stamps as float64 seconds since the first; int stamps are nanoseconds."""
    stamps = np.asarray(stamps)
    if np.issubdtype(stamps.dtype, np.integer):
        return (stamps - stamps[..., :1]).astype(np.float64) * 1e-9
    stamps = stamps.astype(np.float64)
    return stamps - stamps[..., :1]


def _interp(times: np.ndarray, stamps: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Linear interpolation of (F, ...) values at `times`, held constant beyond the stamps."""
    if len(stamps) == 1:
        return np.broadcast_to(values[:1], (len(times),) + values.shape[1:]).copy()
    right = np.clip(np.searchsorted(stamps, times, side='right'), 1, len(stamps) - 1)
    left = right - 1
    w = np.clip((times - stamps[left]) / (stamps[right] - stamps[left]), 0.0, 1.0)
    w = w.reshape((-1,) + (1,) * (values.ndim - 1)).astype(np.float32)
    return values[left] * (1 - w) + values[right] * w


@lru_cache(maxsize=16)
def _lowpass_matrix(n_frames: int) -> np.ndarray:
    """Return the (n_frames, fine) Gaussian weights that low-pass and sample the fine grid."""
    fine = OVERSAMPLING * (n_frames - 1) + 1
    grid = np.arange(fine) / OVERSAMPLING
    centres = np.arange(n_frames)[:, None]
    weights = np.exp(-0.5 * ((grid[None, :] - centres) / SIGMA_STEPS) ** 2)
    weights /= weights.sum(1, keepdims=True)  # truncated at the window ends, renormalised
    weights.setflags(write=False)
    return weights.astype(np.float32)


def resample(stamps: np.ndarray, joints: np.ndarray,
             n_frames: int) -> Tuple[np.ndarray, np.ndarray]:
    """Resample a window onto the fine even grid that `node_features` low-passes to n_frames.

    A joint's positions are interpolated linearly over the frames where it was detected (an
    undetected joint is never pulled towards the origin) and held beyond them; its confidence is
    interpolated over all frames. A joint never detected stays at 0 with confidence 0.

    Args:
        stamps: (F,) strictly increasing, float seconds or int nanoseconds, F >= 2.
        joints: (F, 25, 4) x, y, z, confidence.
        n_frames: time steps of the features (>= 2); the grid has `fine_length(n_frames)` points.

    Returns:
        (fine,) float64 seconds since the first stamp and (fine, 25, 4) float32 joints.
    """
    seconds = stamp_seconds(stamps)
    joints = np.asarray(joints, np.float32)
    fine_times = np.linspace(0.0, seconds[-1], fine_length(n_frames))
    detected = joints[..., 3] > 0.0
    fine = _interp(fine_times, seconds, joints)  # every joint over all frames
    missing = np.flatnonzero(~detected.all(0))   # joints missing in some frames: over the rest
    if len(missing):
        fine[:, missing, :3] = _interp_detected(fine_times, seconds, joints[:, missing, :3],
                                                detected[:, missing])
    return fine_times, fine


def _interp_detected(times: np.ndarray, stamps: np.ndarray, values: np.ndarray,
                     detected: np.ndarray) -> np.ndarray:
    """Interpolate each joint of (F, K, 3) values over its detected frames only, at `times`.

    For every joint at once, the same as `_interp` on that joint's detected frames: linear between
    the detected frames around a time, held beyond the first and last; 0 where never detected.
    """
    count = len(stamps)
    frames = np.arange(count)[:, None]
    last = np.maximum.accumulate(np.where(detected, frames, -1), 0)           # last seen <= f
    first = np.minimum.accumulate(np.where(detected, frames, count)[::-1], 0)[::-1]
    upcoming = np.concatenate([first[1:], first[-1:]])                         # first seen > f
    upcoming[-1] = count
    upcoming = np.where(upcoming < count, upcoming, last)    # after the last detection: hold it
    last = np.where(last >= 0, last, first)                  # before the first: hold that one
    never = last >= count
    frame = np.searchsorted(stamps, times, side='right') - 1
    left, right = last[frame], upcoming[frame]               # (T, K)
    left[never[frame]] = right[never[frame]] = 0
    span = stamps[right] - stamps[left]
    held = span <= 0
    w = np.clip((times[:, None] - stamps[left]) / np.where(held, 1.0, span), 0.0, 1.0)
    w[held] = 0.0
    w = w.astype(np.float32)[..., None]
    joint = np.arange(values.shape[1])
    out = values[left, joint] * (1 - w) + values[right, joint] * w
    out[:, never[0]] = 0.0
    return out


def fine_length(n_frames: int) -> int:
    """Return the points of the fine grid of a window of n_frames output steps."""
    return OVERSAMPLING * (n_frames - 1) + 1


def output_frames(fine: int) -> int:
    """Return the output steps of a fine grid of `fine` points (inverse of `fine_length`)."""
    return (fine - 1) // OVERSAMPLING + 1


def _present_mean(joints: np.ndarray, present: np.ndarray, indices) -> Tuple[np.ndarray, ...]:
    """Mean position (..., T, 3) of the `indices` joints present in the window, and a flag."""
    mask = present[..., list(indices)].astype(np.float32)  # (..., k)
    count = mask.sum(-1)
    total = (joints[..., list(indices), :3] * mask[..., None, :, None]).sum(-2)
    return total / np.maximum(count, 1.0)[..., None, None], count > 0


def _turn(vectors: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Turn (..., *, 3) vectors about the y axis by -angle (...,): the angle's direction -> +x."""
    shape = angle.shape + (1,) * (vectors.ndim - angle.ndim - 1)
    cos, sin = np.cos(angle).reshape(shape), np.sin(angle).reshape(shape)
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    return np.stack([cos * x + sin * z, y, -sin * x + cos * z], -1)


def body_frame(joints: np.ndarray, is_3d: bool) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Express resampled windows in the body frame.

    Args:
        joints: (..., T, 25, 4) resampled windows (see `resample`).
        is_3d: turn about the vertical to the facing direction (3D only: a 2D image has no depth
            to turn into).

    Returns:
        positions (..., T, 25, 3) relative to the centre, in body sizes, joints absent from the
        window at 0; centre (..., T, 3) in body sizes (in the turned frame); present (..., 25).
    """
    joints = np.asarray(joints, np.float32)
    present = joints[..., 3].max(-2) > 0.0                       # (..., 25)
    centre, has_centre = _present_mean(joints, present, (NECK, MID_HIP))
    if not has_centre.all():  # no Neck nor MidHip: the mean of the joints present
        anywhere, _ = _present_mean(joints, present, range(NUM_JOINTS))
        centre = np.where(has_centre[..., None, None], centre, anywhere)
    both = present[..., NECK] & present[..., MID_HIP]
    torso = np.linalg.norm(joints[..., NECK, :3] - joints[..., MID_HIP, :3], axis=-1).mean(-1)
    relative = (joints[..., :3] - centre[..., None, :]) * present[..., None, :, None]
    size = torso.astype(np.float64)  # float64 either way (the spread below is)
    if not (both & (torso > 0)).all():  # no torso: twice the RMS distance to the centre
        count = np.maximum(present.sum(-1) * joints.shape[-3], 1)
        spread = np.sqrt((relative ** 2).sum((-1, -2, -3)) / count)
        size = np.where(both & (torso > 0), torso, 2.0 * spread)
    size = np.where(size > 0, size, 1.0)[..., None, None]
    positions, centre = relative / size[..., None], centre / size
    if is_3d:
        across = np.zeros(joints.shape[:-3] + (3,), np.float32)
        for right, left in PAIRS:
            ok = (present[..., right] & present[..., left])[..., None]
            across += np.where(ok, (joints[..., right, :3] - joints[..., left, :3]).mean(-2), 0)
        angle = np.arctan2(across[..., 2], across[..., 0])      # about y (down): x-z plane
        positions, centre = _turn(positions, angle), _turn(centre, angle)
    return positions.astype(np.float32), centre.astype(np.float32), present


def time_derivative(values: np.ndarray, stamps: np.ndarray) -> np.ndarray:
    """Return d values / dt: central differences inside, one-sided at both ends.

    Args:
        values: (..., T, K, 3).
        stamps: (..., T) seconds, strictly increasing.

    Returns:
        (..., T, K, 3) per second.
    """
    steps = np.arange(values.shape[-3])
    low, high = np.maximum(steps - 1, 0), np.minimum(steps + 1, len(steps) - 1)
    dt = (stamps[..., high] - stamps[..., low])[..., None, None]
    return (values[..., high, :, :] - values[..., low, :, :]) / dt


def node_features(stamps: np.ndarray, joints: np.ndarray, is_3d: bool) -> np.ndarray:
    """Return the 9 body-frame node features of windows on the fine grid of `resample`.

    Per joint and output step: the position, the RMS velocity and the RMS acceleration per
    axis, each low-passed (Gaussian, SIGMA_STEPS output steps) from the fine grid onto the
    n_frames output steps. The RMS values keep the energy of motions faster than the output
    rate (cutting, mixing), which a low-passed velocity would lose, and their ratio is the
    motion's frequency.

    Args:
        stamps: (..., fine) seconds, strictly increasing along the last axis.
        joints: (..., fine, 25, 4) resampled x, y, z, confidence (metres or pixels).
        is_3d: whether the skeletons are metric 3D (see `body_frame`).

    Returns:
        (..., n_frames * 25, 9) float32: position, RMS velocity, RMS acceleration (body sizes,
        per second, per second squared); node t * 25 + j; joints absent from the window 0.
    """
    stamps = np.asarray(stamps, np.float64)
    positions, _, present = body_frame(joints, is_3d)
    velocity = time_derivative(positions, stamps) * present[..., None, :, None]
    acceleration = time_derivative(velocity, stamps)
    lowpass = _lowpass_matrix(output_frames(positions.shape[-3]))
    fine, rest = positions.shape[-3], positions.shape[-2:]
    batch = positions.shape[:-3]

    def smooth(values):
        flat = values.reshape(batch + (fine, rest[0] * rest[1]))
        return (lowpass @ flat).reshape(batch + (len(lowpass),) + rest)
    features = np.concatenate([smooth(positions), np.sqrt(smooth(velocity ** 2)),
                               np.sqrt(smooth(acceleration ** 2))], -1)
    return features.reshape(batch + (len(lowpass) * rest[0], NUM_NODE_FEATURES)).astype(
        np.float32)
