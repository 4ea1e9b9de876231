"""Tests of the drift-free replay schedule."""
import numpy as np
import pytest

from avar_ros.core.data.replay import FRAME, UTTERANCE, ReplaySchedule
from avar_ros.core.data.sequence import SkeletonSequence, Utterance


def _sequence():
    stamps = 10.0 + np.arange(10) / 10.0
    return SkeletonSequence(stamps=stamps, frames=[np.zeros((1, 25, 4))] * 10, is_3d=True,
                            utterances=[Utterance(10.2, 10.55, 'stir it')])


def test_events_come_due_at_scaled_offsets_exactly_once():
    schedule = ReplaySchedule(_sequence(), rate=2.0)
    assert [e.index for e in schedule.due(0.0)] == [0]
    assert schedule.due(0.0) == []
    events = schedule.due(0.3)
    assert [(e.kind, e.index) for e in events] == [(FRAME, 1), (FRAME, 2), (FRAME, 3),
                                                   (FRAME, 4), (FRAME, 5), (UTTERANCE, 0),
                                                   (FRAME, 6)]
    utterance = events[5]
    assert (utterance.start, utterance.time) == pytest.approx((0.1, 0.275))
    assert not schedule.finished
    assert len(schedule.due(100.0)) == 3 and schedule.finished


def test_a_late_call_catches_up_without_shifting_later_events():
    schedule = ReplaySchedule(_sequence())
    schedule.due(0.58)
    assert schedule.next_time() == pytest.approx(0.6)


def test_looping_continues_with_shifted_monotonic_times():
    schedule = ReplaySchedule(_sequence(), loop=True)
    times = [e.time for e in schedule.due(2.5)]
    assert np.all(np.diff(times) >= 0)
    assert schedule.loops_done == 2 and not schedule.finished
    frames = schedule.due(3.0)
    assert frames[0].kind == UTTERANCE
    assert frames[0].time == pytest.approx(2 * schedule.pass_length + 0.55)


def test_bad_rate_is_refused():
    with pytest.raises(ValueError, match='rate'):
        ReplaySchedule(_sequence(), rate=0.0)
