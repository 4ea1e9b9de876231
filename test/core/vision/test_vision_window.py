"""Ring buffer, hop scheduling and skip rules of vision windows."""
import numpy as np
import pytest

from avar_ros.core.vision.window import skip_reason, SlidingWindows


def linear_stream(fps: float, seconds: float, speed=(1.0, 0.5, 0.0)):
    """Synthetic skeleton whose joints all move at `speed` m/s from x = joint index."""
    stamps = np.arange(0.0, seconds + 1e-9, 1.0 / fps)
    joints = np.zeros((len(stamps), 25, 4), np.float32)
    joints[..., 0] = np.arange(25)
    joints[..., :3] += stamps[:, None, None] * np.asarray(speed)
    joints[..., 3] = 0.9
    return stamps, joints


def test_windows_come_every_hop_of_stamp_time_and_hold_the_window_duration():
    stamps, joints = linear_stream(30.0, 6.0)
    windows = SlidingWindows(2.0, 1.0).windows(stamps, joints)
    np.testing.assert_allclose([w.end for w in windows], [2, 3, 4, 5, 6], atol=1e-6)
    assert all(len(w.stamps) == 61 for w in windows)
    assert all(w.end - w.start == pytest.approx(2.0) for w in windows)
    assert all(w.skip_reason is None for w in windows)


def test_no_frame_is_lost_between_windows_when_hop_equals_duration():
    stamps, joints = linear_stream(30.0, 8.0)
    windows = SlidingWindows(2.0, 2.0).windows(stamps, joints)
    used = np.unique(np.concatenate([w.stamps for w in windows]))
    np.testing.assert_allclose(used, stamps)


def test_buffer_keeps_only_what_a_window_can_use():
    stamps, joints = linear_stream(30.0, 10.0)
    buffer = SlidingWindows(2.0, 0.5)
    buffer.windows(stamps, joints)
    assert len(buffer) == 61


def test_a_gap_in_the_stream_resynchronises_instead_of_bursting():
    stamps, joints = linear_stream(30.0, 10.0)
    keep = (stamps < 3.0) | (stamps > 7.0)
    windows = SlidingWindows(2.0, 1.0, min_frames=20).windows(stamps[keep], joints[keep])
    ends = [w.end for w in windows]
    assert np.all(np.diff(ends) > 0.9)
    assert [w.skip_reason for w in windows].count('too_few_frames') >= 1


def test_too_few_frames_and_too_many_missing_joints_are_skipped_with_a_reason():
    stamps, joints = linear_stream(30.0, 2.0)
    assert skip_reason(stamps[:5], joints[:5], 8, 0.5) == 'too_few_frames'
    missing = joints.copy()
    missing[:, :15, 3] = 0.0
    assert skip_reason(stamps, missing, 8, 0.5) == 'too_many_missing_joints'
    assert skip_reason(stamps, joints, 8, 0.5) is None


def test_stamps_going_backwards_are_refused():
    buffer = SlidingWindows(2.0, 1.0)
    buffer.push(1.0, np.zeros((25, 4)))
    with pytest.raises(ValueError, match='not after'):
        buffer.push(0.5, np.zeros((25, 4)))
    with pytest.raises(ValueError, match='shape'):
        buffer.push(2.0, np.zeros((18, 4)))
