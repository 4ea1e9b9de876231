"""Session audio: lines synthesised at their times, chunked on a drift-free schedule."""
import numpy as np
import pytest

from avar_ros.core.speech.audio import NS
from avar_ros.core.speech.replay import AudioChunker, synthesise_track
from avar_ros.core.speech.synthesis import speak, Voice


def test_lines_are_placed_at_their_start():
    lines = [type('U', (), {'start': 1.0, 'text': 'stir the soup'})]
    track, spans = synthesise_track(lines, 3.0, 16000)
    assert len(track) == 48000 and track.dtype == np.int16
    (start, end), = spans
    assert 1.0 <= start < 1.3 and start + 0.5 < end < 3.0
    loud = np.flatnonzero(np.abs(track) > 200)
    assert loud[0] / 16000 == pytest.approx(start, abs=0.02)


def test_voices_differ():
    a, _ = speak('cut the bread', Voice('en-us', 160))
    b, _ = speak('cut the bread', Voice('en-gb', 120))
    assert len(b) > len(a)


def test_chunks_are_due_when_captured_and_stamped_exactly():
    chunker = AudioChunker(np.arange(44100 * 2, dtype=np.int16), 44100, channels=2,
                           chunk_seconds=0.1)
    assert chunker.count == 10 and chunker.due(0.0999) == []
    first, = chunker.due(0.1)
    assert first[0] == 0 and len(first[1]) == 2 * 4410
    rest = chunker.due(10.0)
    assert [offset for offset, _ in rest][:2] == [4410 * NS // 44100, 8820 * NS // 44100]
    assert sum(len(s) for _, s in [first] + rest) == 44100 * 2 and chunker.finished


def test_chunker_refuses_a_chunk_of_no_samples():
    with pytest.raises(ValueError, match='less than one sample'):
        AudioChunker(np.zeros(10, np.int16), 8000, chunk_seconds=1e-5)
