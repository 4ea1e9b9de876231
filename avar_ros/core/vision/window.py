"""Windows of refined skeletons: a ring buffer, hop scheduling and skip rules.

The thesis recorded D_v seconds, stopped, classified and started again, losing the frames that
arrived during inference. Here every frame goes into a ring buffer, and a window over the last
`window_duration` seconds is cut every `hop` seconds of *stamp* time (never wall clock), so windows
may overlap and no frame is lost. Stamps are int nanoseconds (core/stamps.py), so a window's first
and last stamps equal their frames' stamps exactly.
"""
from collections import deque
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.stamps import relative_seconds, seconds_to_ns

STAMP_TOLERANCE = 1_000_000  # ns (1 ms): stamp jitter allowed at window boundaries


@dataclass
class Window:
    """One cut window.

    Attributes:
        stamps: (F,) int64 nanosecond stamps of the buffered frames inside the window.
        joints: (F, 25, 4) float32 x, y, z, confidence of those frames.
        skip_reason: why the window must not be classified, or None.
    """

    stamps: np.ndarray
    joints: np.ndarray
    skip_reason: Optional[str] = None

    @property
    def start(self) -> int:
        """Stamp of the first frame (int ns)."""
        return int(self.stamps[0])

    @property
    def end(self) -> int:
        """Stamp of the last frame (int ns): the stamp of the newest evidence."""
        return int(self.stamps[-1])

    @property
    def seconds(self) -> np.ndarray:
        """(F,) float64 seconds of the frames after the first one, for features."""
        return relative_seconds(self.stamps)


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
    """Ring buffer of refined skeletons (int ns stamps) that cuts a window every `hop` seconds.

    The first window ends at the first frame with stamp >= first stamp + window_duration; each next
    one at the first frame >= previous end + hop (re-synchronised after gaps). A window holds the
    frames with stamp in (end - window_duration - STAMP_TOLERANCE, end], at most the newest
    `max_frames` of them (stamps only bound the buffer when they advance; `evicted` counts the
    frames the cap pushed out).
    """

    def __init__(self, window_duration: float, hop: float, min_frames: int = 8,
                 max_missing_fraction: float = 0.7, max_frames: int = 1000):
        """Configure durations in seconds, the skip rules (see `skip_reason`) and the cap."""
        if window_duration <= 0 or hop <= 0:
            raise ValueError(
                f'window_duration and hop must be > 0 s, got {window_duration}, {hop}')
        self.window_duration = float(window_duration)
        self.hop = float(hop)
        self.min_frames = int(min_frames)
        self.max_missing_fraction = float(max_missing_fraction)
        self.duration_ns = seconds_to_ns(self.window_duration)
        self.hop_ns = seconds_to_ns(self.hop)
        self.max_frames = int(max_frames)
        self.evicted = 0
        self._stamps: deque = deque()
        self._joints: deque = deque()
        self._due: Optional[int] = None

    def reset(self) -> None:
        """Forget every buffered frame and the schedule."""
        self._stamps.clear()
        self._joints.clear()
        self._due = None

    def __len__(self) -> int:
        """Number of buffered frames."""
        return len(self._stamps)

    @property
    def newest(self) -> int:
        """Stamp of the newest buffered frame (int ns).

        Raises:
            IndexError: the buffer is empty.
        """
        return self._stamps[-1]

    def push(self, stamp: int, joints: np.ndarray) -> Optional[Window]:
        """Add one refined skeleton; return the window it completes, if any.

        Args:
            stamp: int nanoseconds; must be greater than the previous stamp.
            joints: (25, 4) x, y, z, confidence.

        Raises:
            TypeError: the stamp is not an integer (float seconds lose nanoseconds).
            ValueError: the stamp does not increase or the skeleton has the wrong shape.
        """
        if not isinstance(stamp, (int, np.integer)):
            raise TypeError(f'stamp must be int nanoseconds, got {type(stamp).__name__}')
        stamp = int(stamp)
        joints = np.asarray(joints, np.float32)
        if joints.shape != (NUM_JOINTS, 4):
            raise ValueError(f'skeleton of shape {joints.shape}, expected ({NUM_JOINTS}, 4)')
        if self._stamps and stamp <= self._stamps[-1]:
            raise ValueError(f'stamp {stamp} ns not after the previous {self._stamps[-1]} ns')
        if self._due is None:
            self._due = stamp + self.duration_ns - STAMP_TOLERANCE
        self._stamps.append(stamp)
        self._joints.append(joints)
        # A frame older than a window can never be used again.
        while self._stamps[0] <= stamp - self.duration_ns - STAMP_TOLERANCE:
            self._stamps.popleft()
            self._joints.popleft()
        while len(self._stamps) > self.max_frames:
            self._stamps.popleft()
            self._joints.popleft()
            self.evicted += 1
        if stamp < self._due:
            return None
        self._due += self.hop_ns
        if self._due <= stamp:  # behind after a gap in the stream
            self._due = stamp + self.hop_ns
        stamps = np.fromiter(self._stamps, np.int64, len(self._stamps))
        frames = np.stack(self._joints)
        return Window(stamps, frames,
                      skip_reason(stamps, frames, self.min_frames, self.max_missing_fraction))

    def windows(self, stamps: np.ndarray, joints: np.ndarray) -> List[Window]:
        """Push a whole refined sequence (int ns stamps); return every window it completes."""
        self.reset()
        out = [self.push(t, j) for t, j in zip(np.asarray(stamps), joints)]
        return [w for w in out if w is not None]
