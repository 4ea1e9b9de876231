"""Windows of refined skeletons: a ring buffer, hop scheduling and skip rules.

The thesis recorded D_v seconds, stopped, classified and started again, losing the frames that
arrived during inference. Here every frame goes into a ring buffer, and a window over the last
`window_duration` seconds is cut every `hop` seconds of *stamp* time (never wall clock), so windows
may overlap and no frame is lost.
"""
from collections import deque
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS

STAMP_TOLERANCE = 1e-3  # s: stamp jitter allowed at window boundaries (2 s at 30 fps = 61 frames)


@dataclass
class Window:
    """One cut window.

    Attributes:
        stamps: (F,) float64 seconds of the buffered frames inside the window.
        joints: (F, 25, 4) float32 x, y, z, confidence of those frames.
        skip_reason: why the window must not be classified, or None.
    """

    stamps: np.ndarray
    joints: np.ndarray
    skip_reason: Optional[str] = None

    @property
    def start(self) -> float:
        """Stamp of the first frame (seconds)."""
        return float(self.stamps[0])

    @property
    def end(self) -> float:
        """Stamp of the last frame (seconds): the stamp of the newest evidence."""
        return float(self.stamps[-1])


def skip_reason(stamps: np.ndarray, joints: np.ndarray, min_frames: int,
                max_missing_fraction: float) -> Optional[str]:
    """Return why a window must not be classified, or None when it may be.

    Args:
        stamps: (F,) seconds.
        joints: (F, 25, 4); confidence 0 marks an undetected joint.
        min_frames: fewest frames a window needs.
        max_missing_fraction: largest allowed share of undetected (frame, joint) entries.
    """
    if len(stamps) < max(min_frames, 2):
        return 'too_few_frames'
    if float(np.mean(joints[..., 3] <= 0.0)) > max_missing_fraction:
        return 'too_many_missing_joints'
    return None


class SlidingWindows:
    """Ring buffer of refined skeletons that cuts a window every `hop` seconds of stamp time.

    The first window ends at the first frame with stamp >= first stamp + window_duration; each next
    one at the first frame >= previous end + hop (re-synchronised after gaps). A window holds the
    frames with stamp in (end - window_duration - STAMP_TOLERANCE, end].
    """

    def __init__(self, window_duration: float, hop: float, min_frames: int = 8,
                 max_missing_fraction: float = 0.7):
        """Configure durations in seconds and the skip rules (see `skip_reason`)."""
        if window_duration <= 0 or hop <= 0:
            raise ValueError(
                f'window_duration and hop must be > 0 s, got {window_duration}, {hop}')
        self.window_duration = float(window_duration)
        self.hop = float(hop)
        self.min_frames = int(min_frames)
        self.max_missing_fraction = float(max_missing_fraction)
        self._stamps: deque = deque()
        self._joints: deque = deque()
        self._due: Optional[float] = None

    def reset(self) -> None:
        """Forget every buffered frame and the schedule."""
        self._stamps.clear()
        self._joints.clear()
        self._due = None

    def __len__(self) -> int:
        """Number of buffered frames."""
        return len(self._stamps)

    @property
    def newest(self) -> float:
        """Stamp of the newest buffered frame (seconds).

        Raises:
            IndexError: the buffer is empty.
        """
        return self._stamps[-1]

    def push(self, stamp: float, joints: np.ndarray) -> Optional[Window]:
        """Add one refined skeleton; return the window it completes, if any.

        Args:
            stamp: seconds; must be greater than the previous stamp.
            joints: (25, 4) x, y, z, confidence.

        Raises:
            ValueError: the stamp does not increase or the skeleton has the wrong shape.
        """
        joints = np.asarray(joints, np.float32)
        if joints.shape != (NUM_JOINTS, 4):
            raise ValueError(f'skeleton of shape {joints.shape}, expected ({NUM_JOINTS}, 4)')
        if self._stamps and stamp <= self._stamps[-1]:
            raise ValueError(
                f'stamp {stamp:.6f} s not after the previous {self._stamps[-1]:.6f} s')
        if self._due is None:
            self._due = stamp + self.window_duration - STAMP_TOLERANCE
        self._stamps.append(float(stamp))
        self._joints.append(joints)
        # A frame older than a window can never be used again.
        while self._stamps[0] <= stamp - self.window_duration - STAMP_TOLERANCE:
            self._stamps.popleft()
            self._joints.popleft()
        if stamp < self._due:
            return None
        self._due += self.hop
        if self._due <= stamp:  # behind after a gap in the stream
            self._due = stamp + self.hop
        stamps = np.fromiter(self._stamps, np.float64, len(self._stamps))
        frames = np.stack(self._joints)
        return Window(stamps, frames,
                      skip_reason(stamps, frames, self.min_frames, self.max_missing_fraction))

    def windows(self, stamps: np.ndarray, joints: np.ndarray) -> List[Window]:
        """Push a whole refined sequence; return every window it completes (for training)."""
        self.reset()
        out = [self.push(float(t), j) for t, j in zip(stamps, joints)]
        return [w for w in out if w is not None]
