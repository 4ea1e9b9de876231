"""Temporal smoothing of the selected skeleton (thesis Algorithm 3), over a duration in seconds."""
from collections import deque

import numpy as np

STAMP_TOLERANCE = 1e-3  # s: stamp jitter allowed at the window's old end


class SkeletonSmoother:
    """Sliding window over the skeletons of the last `duration` seconds.

    The thesis's window is N frames, which is a different time span at 15 and 30 fps; here it is
    the N frames with stamp > newest - duration (0.15 s: 5 frames at 30 fps, 3 at 15, 1 at 5).
    Per joint: position = mean over the frames of the window where the joint was detected;
    confidence = sum of its confidences / N, so a joint missing in some frames loses confidence;
    missing in every frame: position 0, confidence 0. A constant stream comes out unchanged.
    """

    def __init__(self, duration: float = 0.15):
        """Average over the last `duration` (>= 0) seconds; 0 = the newest frame only."""
        if not duration >= 0.0:
            raise ValueError(f'smoothing duration must be >= 0 s, got {duration}')
        self.duration = float(duration)
        self._stamps: deque = deque()
        self._frames: deque = deque()

    def reset(self) -> None:
        """Forget the window (e.g. when the tracked person changes)."""
        self._stamps.clear()
        self._frames.clear()

    def push(self, stamp: float, skeleton: np.ndarray) -> np.ndarray:
        """Add a (25, 4) skeleton taken at `stamp` (s) and return the smoothed (25, 4) one."""
        self._stamps.append(float(stamp))
        self._frames.append(np.asarray(skeleton, dtype=np.float32))
        while self._stamps[0] <= stamp - self.duration - STAMP_TOLERANCE:
            self._stamps.popleft()
            self._frames.popleft()
        window = np.stack(self._frames)
        confidence = window[..., 3]
        detected = confidence > 0
        count = detected.sum(axis=0)
        sums = (window[..., :3] * detected[..., None]).sum(axis=0)
        out = np.zeros_like(window[0])
        seen = count > 0
        out[seen, :3] = sums[seen] / count[seen, None]
        out[:, 3] = confidence.sum(axis=0) / len(window)
        return out
