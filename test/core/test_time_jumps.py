"""Stamps that step back or jump back, stamp gaps, and the frame cap of the vision buffer."""
import numpy as np
import pytest

from avar_ros.core.stamps import NS_PER_S
from avar_ros.core.time_jumps import (classify_step, frames_missing, IN_ORDER, JUMPED_BACK,
                                      OUT_OF_ORDER)
from avar_ros.core.vision.window import SlidingWindows


@pytest.mark.parametrize('stamp, last, expected', [
    (5.0, None, IN_ORDER), (5.1, 5.0, IN_ORDER), (5.0, 5.0, OUT_OF_ORDER),
    (4.0, 5.0, OUT_OF_ORDER), (3.99, 5.0, JUMPED_BACK),
    (1_765_800_000_500_000_000, 1_765_800_001_600_000_000, JUMPED_BACK)])  # int ns
def test_classify_step(stamp, last, expected):
    max_gap = 1_000_000_000 if isinstance(stamp, int) else 1.0
    assert classify_step(stamp, last, max_gap) == expected


@pytest.mark.parametrize('step, expected', [(1 / 30, 0), (2 / 30, 1), (0.1, 2), (0.9, 26),
                                            (1.5, 0), (0.0, 0), (-0.1, 0)])
def test_frames_missing_at_30_fps(step, expected):
    assert frames_missing(step, 1 / 30, 1.0) == expected


def test_frames_missing_is_off_without_a_nominal_rate():
    assert frames_missing(0.5, 0.0, 1.0) == 0


def test_vision_buffer_keeps_at_most_max_frames_under_tiny_stamp_steps():
    windows = SlidingWindows(2.0, 2.0, max_frames=100)
    joints = np.ones((25, 4), np.float32)
    t0 = 1_765_800_000 * NS_PER_S + 123_456_789  # int ns, December 2026
    for i in range(5000):  # 1 us steps: no window ever completes, stamps never expire a frame
        assert windows.push(t0 + i * 1000, joints) is None
    assert len(windows) == 100 and windows.evicted == 4900
    assert windows.newest == t0 + 4999 * 1000
