"""Endpointing on stamped chunks: onsets, ends, speculation, exact stamps, stream changes."""
import numpy as np
import pytest

from avar_ros.core.speech.audio import NS, sample_time_ns
from avar_ros.core.speech.endpoint import EndpointConfig, Endpointer

RATE = 16000
FRAME = 320  # 20 ms at 16 kHz
T0 = 5_000 * NS + 7


def signal(bursts, seconds=3.0, rate=RATE, seed=0):
    """Faint noise (-70 dBFS) with 0.3-amplitude tone bursts at (start, end) sample indices."""
    x = np.random.default_rng(seed).normal(0, 3e-4, int(seconds * rate)).astype(np.float32)
    for a, b in bursts:
        x[a:b] += 0.3 * np.sin(2 * np.pi * 300 * np.arange(b - a) / rate)
    return x


def feed(endpointer, x, chunk, rate=RATE, t0=T0):
    """Push `x` in chunks of `chunk` samples stamped on the sample clock; return the segments."""
    out = []
    for begin in range(0, len(x), chunk):
        out += endpointer.push(x[begin:begin + chunk], sample_time_ns(t0, begin, rate), rate)
    return out


@pytest.mark.parametrize('chunk', [160, 331, 1600], ids=['half-frame', 'odd', '100ms'])
def test_burst_on_the_frame_grid_gives_exact_stamps(chunk):
    segments = feed(Endpointer(), signal([(50 * FRAME, 100 * FRAME)]), chunk)
    final = [s for s in segments if s.final]
    assert len(final) == 1 and final[0].serial == 1
    assert final[0].start_ns == T0 + 50 * FRAME * NS // RATE == T0 + 1_000_000_000
    assert final[0].end_ns == T0 + 2_000_000_000


def test_speculative_segment_comes_at_the_pause_and_holds_the_same_speech():
    segments = feed(Endpointer(), signal([(50 * FRAME, 100 * FRAME)]), 320)
    speculative, final = segments
    assert not speculative.final and final.final
    assert (speculative.serial, speculative.speech_end) == (final.serial, final.speech_end)
    assert len(speculative.audio) == (100 - 50 + 10 + 5) * FRAME  # pre-roll + speech + 0.1 s
    assert len(final.audio) == (100 - 50 + 10 + 15) * FRAME  # ... + the 0.3 s end silence


def test_short_pause_keeps_one_utterance():
    x = signal([(50 * FRAME, 80 * FRAME), (88 * FRAME, 110 * FRAME)])  # 160 ms gap
    final = [s for s in feed(Endpointer(), x, 320) if s.final]
    assert len(final) == 1
    assert (final[0].start_ns, final[0].end_ns) == (T0 + NS, T0 + 110 * FRAME * NS // RATE)


def test_click_is_dropped():
    endpointer = Endpointer()
    assert [s for s in feed(endpointer, signal([(50 * FRAME, 54 * FRAME)]), 320) if s.final] == []
    assert endpointer.dropped_short == 1


def test_long_speech_is_cut_at_max_utterance():
    endpointer = Endpointer(EndpointConfig(max_utterance=1.0))
    final = [s for s in feed(endpointer, signal([(10 * FRAME, 110 * FRAME)], 4.0), 320)
             if s.final]
    assert len(final) == 2
    assert final[0].end_ns - final[0].start_ns == NS


def test_stamps_follow_each_chunk_not_a_running_count():
    """A chunk stamped 10 ms later than the count (clock jitter) moves the samples after it."""
    endpointer = Endpointer()
    x = signal([(50 * FRAME, 100 * FRAME)])
    out = endpointer.push(x[:16000], T0, RATE)
    out += endpointer.push(x[16000:], T0 + NS + 10_000_000, RATE)
    final = [s for s in out if s.final][0]
    assert final.start_ns == T0 + NS + 10_000_000  # speech starts at sample 16000
    assert final.end_ns == T0 + 2 * NS + 10_000_000


def test_rate_change_ends_the_stream_and_restarts():
    endpointer = Endpointer()
    a = feed(endpointer, signal([(50 * FRAME, 100 * FRAME)], 2.2), 320)
    t1 = T0 + 10 * NS
    b = feed(endpointer, signal([(44100, 88200)], 3.0, 44100), 4410, 44100, t1)
    assert [s.start_ns for s in a + b if s.final] == [T0 + NS, t1 + NS]
    assert [s.end_ns for s in a + b if s.final] == [T0 + 2 * NS, t1 + 2 * NS]
    assert endpointer.rate == 44100


def test_jump_forward_ends_the_utterance_in_progress():
    endpointer = Endpointer()
    x = signal([(50 * FRAME, 100 * FRAME)])
    out = endpointer.push(x[:80 * FRAME], T0, RATE)
    out += endpointer.push(x[80 * FRAME:], T0 + 60 * NS, RATE)
    final = [s for s in out if s.final]
    assert final[0].end_ns == T0 + 80 * FRAME * NS // RATE


def test_cancel_drops_the_utterance_in_progress():
    endpointer = Endpointer()
    x = signal([(50 * FRAME, 100 * FRAME)])
    endpointer.push(x[:70 * FRAME], T0, RATE)
    endpointer.cancel()
    out = endpointer.push(x[70 * FRAME:], T0 + 70 * FRAME * NS // RATE, RATE)
    assert [s.start_ns for s in out if s.final] == [T0 + 70 * FRAME * NS // RATE]


def test_invalid_config_is_named():
    with pytest.raises(ValueError, match='speculate_silence'):
        Endpointer(EndpointConfig(speculate_silence=0.5, end_silence=0.3))
