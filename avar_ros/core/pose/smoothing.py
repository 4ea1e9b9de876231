"""Temporal smoothing of the selected skeleton (thesis Algorithm 3)."""
from collections import deque

import numpy as np


class SkeletonSmoother:
    """Sliding window over the last N selected skeletons.

    Per joint: position = mean over the frames of the window where the joint was detected;
    confidence = sum of its confidences / N, so a joint missing in some frames loses confidence;
    missing in every frame: position 0, confidence 0. While fewer than N frames have arrived
    (after a start or a reset), N is the number of frames so far, so a constant stream comes out
    unchanged.
    """

    def __init__(self, window: int = 5):
        """Keep the last `window` (>= 1) skeletons."""
        if window < 1:
            raise ValueError(f'smoothing window must be >= 1, got {window}')
        self._frames = deque(maxlen=window)

    def reset(self) -> None:
        """Forget the window (e.g. when the tracked person changes)."""
        self._frames.clear()

    def push(self, skeleton: np.ndarray) -> np.ndarray:
        """Add a (25, 4) skeleton and return the smoothed (25, 4) skeleton."""
        self._frames.append(np.asarray(skeleton, dtype=np.float32))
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
