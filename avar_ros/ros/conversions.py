"""Conversions between avar_msgs messages and the plain numpy values of the core."""
import math

import numpy as np
from builtin_interfaces.msg import Time

from avar_msgs.msg import ActivityProbabilities, Keypoint, Skeleton


def stamp_to_sec(stamp: Time) -> float:
    """Return a builtin_interfaces/Time as float seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def sec_to_stamp(seconds: float) -> Time:
    """Return float seconds as builtin_interfaces/Time (rounded to the nanosecond)."""
    nanos = int(round(seconds * 1e9))
    return Time(sec=nanos // 1_000_000_000, nanosec=nanos % 1_000_000_000)


def skeleton_to_array(skeleton: Skeleton) -> np.ndarray:
    """Return the keypoints of one Skeleton as a (K, 4) float32 array (x, y, z, confidence)."""
    return np.array([(k.x, k.y, k.z, k.confidence) for k in skeleton.keypoints],
                    dtype=np.float32).reshape(-1, 4)


def array_to_skeleton(joints: np.ndarray, person_id: int = -1) -> Skeleton:
    """Return a Skeleton from a (K, 4) array of (x, y, z, confidence)."""
    return Skeleton(person_id=int(person_id), keypoints=[
        Keypoint(x=float(x), y=float(y), z=float(z), confidence=float(c))
        for x, y, z, c in np.asarray(joints, dtype=np.float64)])


def probabilities_message(result, stamp_sec: float, window_start_sec: float,
                          source: str, frame_id: str = '') -> ActivityProbabilities:
    """Build an ActivityProbabilities from a core `Prediction`-like result."""
    msg = ActivityProbabilities()
    msg.header.stamp = sec_to_stamp(stamp_sec)
    msg.header.frame_id = frame_id
    msg.window_start = sec_to_stamp(window_start_sec)
    msg.source = source
    msg.labels = list(result.labels)
    msg.probabilities = [float(p) for p in result.probabilities]
    msg.label = result.label
    msg.confidence = float(result.confidence) if math.isfinite(result.confidence) else 0.0
    return msg
