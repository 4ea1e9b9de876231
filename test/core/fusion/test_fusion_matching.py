"""Temporal matching: which audio results a vision window fuses."""
import pytest

from avar_ros.core.fusion.matching import AudioBuffer, GraceQueue


def buffer_with(*ends):
    buffer = AudioBuffer(capacity=8)
    for end in ends:
        buffer.add(end, f'utterance@{end}')
    return buffer


@pytest.mark.parametrize('end, matches', [
    (11.0, True),     # inside the window [10, 12]
    (12.0, True),     # at the window's end
    (8.5, True),      # 1.5 s before the window, memory 2 s
    (8.0, True),      # exactly at the memory limit
    (7.9, False),     # older than the memory
    (12.1, False),    # after the window: belongs to a later one
], ids=['inside', 'at-end', 'before-in-memory', 'memory-limit', 'too-old', 'after'])
def test_match_window_and_memory(end, matches):
    found = buffer_with(end).latest(10.0, 12.0, memory=2.0)
    assert (found is not None) == matches


def test_latest_utterance_wins():
    buffer = buffer_with(11.5, 9.0, 10.5)
    assert buffer.latest(10.0, 12.0, 2.0) == 'utterance@11.5'
    assert [end for end, _ in buffer.matching(10.0, 12.0, 2.0)] == [9.0, 10.5, 11.5]


def test_buffer_is_bounded_and_drops_oldest():
    buffer = AudioBuffer(capacity=3)
    for end in (5.0, 1.0, 4.0, 2.0, 3.0):
        buffer.add(end, end)
    assert len(buffer) == 3
    assert [end for end, _ in buffer.matching(0.0, 10.0, 0.0)] == [3.0, 4.0, 5.0]


def test_drop_before_forgets_old_results():
    buffer = buffer_with(1.0, 2.0, 3.0)
    buffer.drop_before(2.0)
    assert [end for end, _ in buffer.matching(0.0, 10.0, 0.0)] == [2.0, 3.0]


def test_empty_buffer_matches_nothing():
    assert AudioBuffer().latest(0.0, 1.0, 5.0) is None


def test_int_nanosecond_stamps_match_exactly_at_the_memory_limit():
    epoch = 1_780_000_000_123_456_789  # ns
    start, end, memory = epoch, epoch + 2_000_000_000, 1_000_000_000
    buffer = buffer_with(start - memory - 1, start - memory, end, end + 1)
    assert [e for e, _ in buffer.matching(start, end, memory)] == [start - memory, end]


def test_grace_zero_releases_every_vision_result_at_once():
    queue = GraceQueue(0.0)
    queue.push(12.0, 'window@12', now=100.0)
    assert queue.ready(100.0) == ['window@12'] and len(queue) == 0


def test_a_vision_result_waits_for_its_grace_period_without_later_audio():
    queue = GraceQueue(0.8)
    queue.push(12.0, 'window@12', now=100.0)
    queue.heard(11.5)  # an utterance inside the window: more may follow before 12
    assert queue.ready(100.79) == []
    assert queue.ready(100.8) == ['window@12']


def test_audio_ending_after_the_window_releases_it_early():
    queue = GraceQueue(5.0)
    queue.push(12.0, 'window@12', now=100.0)
    queue.push(14.0, 'window@14', now=101.0)
    queue.heard(12.0)  # ended at the first window's end: nothing inside it can still come
    assert queue.ready(101.5) == ['window@12']
    queue.heard(15.0)
    assert queue.ready(101.6) == ['window@14']


def test_waiting_results_leave_in_arrival_order():
    queue = GraceQueue(1.0)
    for i, end in enumerate((12.0, 14.0, 16.0)):
        queue.push(end, f'window@{end:g}', now=100.0 + 0.1 * i)
    assert queue.ready(100.5) == []
    assert queue.ready(101.15) == ['window@12', 'window@14']
    assert queue.ready(102.0) == ['window@16']


def test_negative_grace_is_refused():
    with pytest.raises(ValueError, match='grace'):
        GraceQueue(-0.1)
