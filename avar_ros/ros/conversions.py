"""Conversions between avar_msgs messages and the plain numpy values of the core."""
import math

import numpy as np
from builtin_interfaces.msg import Time

from avar_msgs.msg import ActivityProbabilities, Keypoint, Skeleton
from avar_ros.core.stamps import NS_PER_S


def stamp_to_ns(stamp: Time) -> int:
    """Return a builtin_interfaces/Time as int nanoseconds (exact; see core/stamps.py)."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def ns_to_stamp(nanoseconds: int) -> Time:
    """Return int nanoseconds as builtin_interfaces/Time; `stamp_to_ns` inverts it exactly."""
    nanoseconds = int(nanoseconds)
    return Time(sec=nanoseconds // NS_PER_S, nanosec=nanoseconds % NS_PER_S)


def skeleton_to_array(skeleton: Skeleton) -> np.ndarray:
    """Return the keypoints of one Skeleton as a (K, 4) float32 array (x, y, z, confidence)."""
    return np.array([(k.x, k.y, k.z, k.confidence) for k in skeleton.keypoints],
                    dtype=np.float32).reshape(-1, 4)


def array_to_skeleton(joints: np.ndarray, person_id: int = -1) -> Skeleton:
    """Return a Skeleton from a (K, 4) array of (x, y, z, confidence)."""
    return Skeleton(person_id=int(person_id), keypoints=[
        Keypoint(x=float(x), y=float(y), z=float(z), confidence=float(c))
        for x, y, z, c in np.asarray(joints, dtype=np.float64)])


def probabilities_message(result, stamp_ns: int, window_start_ns: int,
                          source: str, frame_id: str = '') -> ActivityProbabilities:
    """Build an ActivityProbabilities from a core `Prediction`-like result (stamps in int ns)."""
    msg = ActivityProbabilities()
    msg.header.stamp = ns_to_stamp(stamp_ns)
    msg.header.frame_id = frame_id
    msg.window_start = ns_to_stamp(window_start_ns)
    msg.source = source
    msg.labels = list(result.labels)
    msg.probabilities = [float(p) for p in result.probabilities]
    msg.label = result.label
    msg.confidence = float(result.confidence) if math.isfinite(result.confidence) else 0.0
    return msg
