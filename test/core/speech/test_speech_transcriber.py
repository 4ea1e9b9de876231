"""Streaming transcription: speculation at pauses, refusals, cancel, the real recogniser."""
import threading
from dataclasses import replace

import numpy as np

from avar_ros.core.speech.audio import NS, sample_time_ns, to_int16
from avar_ros.core.speech.recogniser import Recognition
from avar_ros.core.speech.replay import synthesise_track
from avar_ros.core.speech.transcriber import StreamingTranscriber

RATE = 16000
FRAME = 320
T0 = 77 * NS


class CountingRecogniser:
    """Answers the audio length; counts calls (the decoding logic under test, not Whisper).

    With `defer`, a decode without `second_look` comes back pending, as Whisper's does for a
    transcript that names no activity; `second_look` marks the text.
    """

    def __init__(self, gate=None, defer=False):
        self.calls, self.looks = [], []
        self.gate = gate
        self.defer = defer

    def transcribe(self, audio, second_look=True):
        if self.gate is not None:
            self.gate.wait(10.0)
        self.calls.append(len(audio))
        result = Recognition(f'{len(audio)} samples', 0.9, pending=self.defer or None)
        return self.second_look(result) if second_look else result

    def second_look(self, result):
        if result.pending is None:
            return result
        self.looks.append(result.text)
        return replace(result, text=result.text + ' looked', pending=None)


def tone(bursts, seconds=3.0):
    x = np.random.default_rng(0).normal(0, 3e-4, int(seconds * RATE))
    for a, b in bursts:
        x[a:b] += 0.3 * np.sin(2 * np.pi * 300 * np.arange(b - a) / RATE)
    return to_int16(x)


def push_all(transcriber, samples, chunk=800, rate=RATE):
    for begin in range(0, len(samples), chunk):
        assert transcriber.push(samples[begin:begin + chunk], 1, rate,
                                sample_time_ns(T0, begin, rate)) is None


def test_speculative_decode_is_published_once_the_endpoint_confirms_it():
    out, recogniser = [], CountingRecogniser()
    transcriber = StreamingTranscriber(recogniser, out.append)
    push_all(transcriber, tone([(50 * FRAME, 100 * FRAME)]))
    assert transcriber.wait_idle(10.0)
    transcriber.close()
    assert len(recogniser.calls) == 1 and len(out) == 1
    assert out[0].speculative_hit and (out[0].start_ns, out[0].end_ns) == (T0 + NS, T0 + 2 * NS)


def test_speech_after_the_pause_discards_the_speculation():
    out, recogniser = [], CountingRecogniser()
    transcriber = StreamingTranscriber(recogniser, out.append, threaded=False)
    push_all(transcriber, tone([(50 * FRAME, 80 * FRAME), (90 * FRAME, 120 * FRAME)]), 320)
    # one speculation per pause: the first is outdated by the resumed speech, the second is used
    assert recogniser.calls == [(80 - 40 + 5) * FRAME, (120 - 40 + 5) * FRAME]
    assert len(out) == 1 and out[0].text == f'{(120 - 40 + 5) * FRAME} samples'
    assert out[0].end_ns == T0 + 120 * FRAME * NS // RATE


def test_only_a_confirmed_speculation_gets_the_deferred_second_look():
    out, recogniser = [], CountingRecogniser(defer=True)
    transcriber = StreamingTranscriber(recogniser, out.append, threaded=False)
    push_all(transcriber, tone([(50 * FRAME, 80 * FRAME), (90 * FRAME, 120 * FRAME)]), 320)
    assert len(recogniser.calls) == 2  # two speculations, the first outdated by more speech
    assert recogniser.looks == [f'{(120 - 40 + 5) * FRAME} samples']
    assert [m.text for m in out] == [f'{(120 - 40 + 5) * FRAME} samples looked']
    assert out[0].speculative_hit


def test_the_second_look_of_a_speculative_hit_runs_on_the_worker():
    out, recogniser = [], CountingRecogniser(defer=True)
    transcriber = StreamingTranscriber(recogniser, out.append)
    push_all(transcriber, tone([(50 * FRAME, 100 * FRAME)]))
    assert transcriber.wait_idle(10.0)
    transcriber.close()
    assert len(recogniser.calls) == 1 and len(recogniser.looks) == 1
    assert len(out) == 1 and out[0].text.endswith(' looked') and out[0].speculative_hit


def test_final_waits_for_a_speculative_decode_still_running():
    gate = threading.Event()
    out = []
    transcriber = StreamingTranscriber(CountingRecogniser(gate), out.append)
    push_all(transcriber, tone([(50 * FRAME, 100 * FRAME)]))
    assert out == []
    gate.set()
    assert transcriber.wait_idle(10.0)
    transcriber.close()
    assert len(out) == 1


def test_bad_chunks_are_refused_and_counted_and_the_stream_goes_on():
    out = []
    transcriber = StreamingTranscriber(CountingRecogniser(), out.append, threaded=False)
    x = tone([(50 * FRAME, 100 * FRAME)])
    assert transcriber.push(x[:16000], 1, RATE, T0) is None
    assert transcriber.push(x[:100], 1, 1000, T0 + NS) == 'rate'
    assert transcriber.push(x[:101], 2, RATE, T0 + NS) == 'interleave'
    assert transcriber.push(x[:0], 1, RATE, T0 + NS) == 'empty'
    assert transcriber.push(x[:100], 0, RATE, T0 + NS) == 'channels'
    assert transcriber.push(x[:800], 1, RATE, T0) == 'stamp_back'
    assert transcriber.push(np.zeros(RATE * 11, np.int16), 1, RATE, T0 + NS) == 'huge'
    assert transcriber.push(x[16000:], 1, RATE, T0 + NS) is None
    assert len(out) == 1 and (out[0].start_ns, out[0].end_ns) == (T0 + NS, T0 + 2 * NS)
    assert {k: v for k, v in transcriber.counters.items() if k.startswith('rejected')} == {
        'rejected_rate': 1, 'rejected_interleave': 1, 'rejected_empty': 1,
        'rejected_channels': 1, 'rejected_stamp_back': 1, 'rejected_huge': 1}


def test_cancel_drops_pending_work():
    out = []
    transcriber = StreamingTranscriber(CountingRecogniser(), out.append, threaded=False)
    x = tone([(50 * FRAME, 100 * FRAME)])
    push_all(transcriber, x[:90 * FRAME], 320)
    transcriber.cancel()
    transcriber.flush()
    assert out == []


def test_real_recogniser_transcribes_a_stereo_44k_session(recogniser):
    lines = [type('U', (), {'start': 0.5, 'text': 'I am going to sweep the floor'}),
             type('U', (), {'start': 4.0, 'text': 'please wipe the table'})]
    track, spans = synthesise_track(lines, 6.0, 44100, snr_db=20)
    stereo = np.repeat(track, 2)
    out = []
    transcriber = StreamingTranscriber(recogniser, out.append, threaded=False)
    for begin in range(0, len(track), 4410):
        transcriber.push(stereo[2 * begin:2 * (begin + 4410)], 2, 44100,
                         sample_time_ns(T0, begin, 44100))
    transcriber.flush()
    assert len(out) == 2
    assert 'sweep' in out[0].text.lower() and 'wipe' in out[1].text.lower()
    for result, (start, end) in zip(out, spans):
        assert abs((result.start_ns - T0) / NS - start) < 0.08
        assert abs((result.end_ns - T0) / NS - end) < 0.1
