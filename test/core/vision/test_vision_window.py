"""Ring buffer, hop scheduling and skip rules of vision windows."""
import numpy as np
import pytest
from vision_helpers import linear_stream

from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.core.vision.window import skip_reason, SlidingWindows

EPOCH = 1_780_000_000 * NS_PER_S + 123_456_789  # ns: today's epoch with odd nanoseconds


def test_windows_come_every_hop_of_stamp_time_and_hold_the_window_duration():
    stamps, joints = linear_stream(30.0, 6.0)
    windows = SlidingWindows(2.0, 1.0).windows(EPOCH + seconds_to_ns(stamps), joints)
    np.testing.assert_allclose([(w.end - EPOCH) / NS_PER_S for w in windows], [2, 3, 4, 5, 6],
                               atol=1e-6)
    assert all(len(w.stamps) == 61 for w in windows)
    assert all(w.end - w.start == 2 * NS_PER_S for w in windows)
    assert all(w.skip_reason is None for w in windows)


def test_window_stamps_are_the_frames_stamps_exactly_at_epoch_scale():
    stamps = EPOCH + np.arange(90, dtype=np.int64) * 33_333_337  # 30 fps with odd nanoseconds
    joints = np.broadcast_to(linear_stream(30.0, 3.0)[1][:1], (90, 25, 4))
    windows = SlidingWindows(2.0, 1.0).windows(stamps, joints)
    assert [(w.start, w.end) for w in windows] == [(int(stamps[0]), int(stamps[60]))]
    assert isinstance(windows[0].end, int) and windows[0].stamps.dtype == np.int64
    np.testing.assert_array_equal(windows[0].stamps, stamps[:61])
    np.testing.assert_allclose(windows[0].seconds, np.arange(61) * 0.033333337, atol=1e-12)


def test_float_seconds_are_refused_as_stamps():
    with pytest.raises(TypeError, match='int nanoseconds'):
        SlidingWindows(2.0, 1.0).push(1.78e9, np.zeros((25, 4)))


def test_no_frame_is_lost_between_windows_when_hop_equals_duration():
    stamps, joints = linear_stream(30.0, 8.0)
    windows = SlidingWindows(2.0, 2.0).windows(seconds_to_ns(stamps), joints)
    used = np.unique(np.concatenate([w.stamps for w in windows]))
    np.testing.assert_array_equal(used, seconds_to_ns(stamps))


def test_buffer_keeps_only_what_a_window_can_use():
    stamps, joints = linear_stream(30.0, 10.0)
    buffer = SlidingWindows(2.0, 0.5)
    buffer.windows(seconds_to_ns(stamps), joints)
    assert len(buffer) == 61


def test_a_gap_in_the_stream_resynchronises_instead_of_bursting():
    stamps, joints = linear_stream(30.0, 10.0)
    keep = (stamps < 3.0) | (stamps > 7.0)
    windows = SlidingWindows(2.0, 1.0, min_frames=20).windows(seconds_to_ns(stamps[keep]),
                                                              joints[keep])
    ends = [w.end for w in windows]
    assert np.all(np.diff(ends) > 0.9 * NS_PER_S)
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
    buffer.push(EPOCH, np.zeros((25, 4)))
    with pytest.raises(ValueError, match='not after'):
        buffer.push(EPOCH - 1, np.zeros((25, 4)))
    with pytest.raises(ValueError, match='shape'):
        buffer.push(EPOCH + NS_PER_S, np.zeros((18, 4)))
