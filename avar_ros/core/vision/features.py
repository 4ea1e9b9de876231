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
# Shoulder and hip of each side: right minus left points across the body, normal to its facing.
RIGHT_SIDE = np.array([JOINT_INDEX['RShoulder'], JOINT_INDEX['RHip']])
LEFT_SIDE = np.array([JOINT_INDEX['LShoulder'], JOINT_INDEX['LHip']])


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
    right = np.maximum(np.minimum(np.searchsorted(stamps, times, side='right'),
                                  len(stamps) - 1), 1)
    left = right - 1
    w = _unit_clip((times - stamps[left]) / (stamps[right] - stamps[left]))
    w = w.reshape((-1,) + (1,) * (values.ndim - 1)).astype(np.float32)
    return values[left] * (1 - w) + values[right] * w


def _unit_clip(x: np.ndarray) -> np.ndarray:
    """Clip x to [0, 1] in its own memory (np.clip costs several times more on small arrays)."""
    return np.maximum(np.minimum(x, 1.0, out=x), 0.0, out=x)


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
    fine = fine_length(n_frames)
    fine_times = np.arange(fine) * (seconds[-1] / (fine - 1))
    resampled = np.empty((fine,) + joints.shape[1:], np.float32)
    resampled[..., 3] = _interp(fine_times, seconds, joints[..., 3])
    resampled[..., :3] = _interp_detected(fine_times, seconds, joints)
    return fine_times, resampled


def _interp_detected(times: np.ndarray, stamps: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """Interpolate each joint's position over its detected frames only, at `times`.

    Per joint, the same as `_interp` on that joint's detected frames: linear between the detected
    frames around a time, held beyond the first and last; 0 where never detected. All joints go
    through one `np.interp` per axis: joint k's detected stamps are shifted by k times a span
    longer than the window, and its query times are clamped to its own first and last detection.

    Args:
        times: (T,) query seconds, within [stamps[0], stamps[-1]].
        stamps: (F,) strictly increasing seconds.
        joints: (F, K, 4) x, y, z, confidence; detected where the confidence is > 0.

    Returns:
        (T, K, 3) float32.
    """
    detected = joints[..., 3] > 0.0
    out = np.zeros((len(times), joints.shape[1], 3), np.float32)
    counts = detected.sum(0)
    seen = np.flatnonzero(counts)
    if not len(seen):
        return out
    joint, frame = np.nonzero(detected[:, seen].T)  # sorted by joint, then by frame
    shift = stamps[-1] - stamps[0] + 1.0
    points = stamps[frame] + joint * shift
    ends = np.cumsum(counts[seen])
    first, last = stamps[frame[ends - counts[seen]]], stamps[frame[ends - 1]]
    queries = np.minimum(np.maximum(times, first[:, None]), last[:, None])
    queries += np.arange(len(seen))[:, None] * shift     # (K', T)
    known = np.take(joints.reshape(-1, joints.shape[-1]), frame * joints.shape[1] + seen[joint],
                    axis=0).T                              # (4, points): x, y, z, confidence
    queries = queries.ravel()
    for axis in range(3):
        out[:, seen, axis] = np.interp(queries, points, known[axis]).reshape(len(seen), -1).T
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


def _turned(joints: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Return (..., T, 25, 4) joints turned about the y axis by -angle (...,): angle -> +x."""
    shape = angle.shape + (1, 1)
    cos, sin = np.cos(angle).reshape(shape), np.sin(angle).reshape(shape)
    x, z = joints[..., 0], joints[..., 2]
    turned = joints.copy()
    turned[..., 0] = cos * x + sin * z
    turned[..., 2] = cos * z - sin * x
    return turned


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
    if is_3d:  # the turn first: centre, sizes and presence do not change under it
        ok = (present[..., RIGHT_SIDE] & present[..., LEFT_SIDE])[..., None, :, None]
        across = ((joints[..., RIGHT_SIDE, :3] - joints[..., LEFT_SIDE, :3]) * ok).sum((-3, -2))
        angle = np.arctan2(across[..., 2], across[..., 0])      # about y (down): x-z plane
        joints = _turned(joints, angle)
    centre, has_centre = _present_mean(joints, present, (NECK, MID_HIP))
    if not has_centre.all():  # no Neck nor MidHip: the mean of the joints present
        anywhere, _ = _present_mean(joints, present, range(NUM_JOINTS))
        centre = np.where(has_centre[..., None, None], centre, anywhere)
    both = present[..., NECK] & present[..., MID_HIP]
    spine = joints[..., NECK, :3] - joints[..., MID_HIP, :3]
    torso = np.sqrt((spine * spine).sum(-1)).mean(-1)
    relative = (joints[..., :3] - centre[..., None, :]) * present[..., None, :, None]
    size = torso.astype(np.float64)  # float64 either way (the spread below is)
    if not (both & (torso > 0)).all():  # no torso: twice the RMS distance to the centre
        count = np.maximum(present.sum(-1) * joints.shape[-3], 1)
        spread = np.sqrt((relative ** 2).sum((-1, -2, -3)) / count)
        size = np.where(both & (torso > 0), torso, 2.0 * spread)
    size = np.where(size > 0, size, 1.0)[..., None, None]
    positions, centre = relative / size[..., None], centre / size
    return positions.astype(np.float32), centre.astype(np.float32), present


def time_derivative(values: np.ndarray, stamps: np.ndarray) -> np.ndarray:
    """Return d values / dt: central differences inside, one-sided at both ends.

    Args:
        values: (..., T, K, 3).
        stamps: (..., T) seconds, strictly increasing.

    Returns:
        (..., T, K, 3) per second.
    """
    if values.shape[-3] < 3:  # two steps: the one difference for both
        dt = (stamps[..., 1:] - stamps[..., :1])[..., None, None]
        return np.concatenate([values[..., 1:, :, :] - values[..., :1, :, :]] * 2, -3) / dt
    out = np.empty(np.broadcast_shapes(values.shape, stamps.shape + (1, 1)), np.result_type(
        values, stamps))
    out[..., 1:-1, :, :] = values[..., 2:, :, :] - values[..., :-2, :, :]
    out[..., :1, :, :] = values[..., 1:2, :, :] - values[..., :1, :, :]
    out[..., -1:, :, :] = values[..., -1:, :, :] - values[..., -2:-1, :, :]
    dt = np.empty(stamps.shape)
    dt[..., 1:-1] = stamps[..., 2:] - stamps[..., :-2]
    dt[..., :1] = stamps[..., 1:2] - stamps[..., :1]
    dt[..., -1:] = stamps[..., -1:] - stamps[..., -2:-1]
    out /= dt[..., None, None]
    return out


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
