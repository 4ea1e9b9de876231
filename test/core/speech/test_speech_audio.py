"""Chunk checks, down-mixing, resampling, WAV round trip and integer stamp arithmetic."""
import numpy as np
import pytest

from avar_ros.core.speech.audio import (
    add_noise, chunk_problem, NS, read_wav, resample, sample_time_ns, SampleClock, speech_power,
    to_mono, write_wav)


@pytest.mark.parametrize('rate, channels, n, reason', [
    (16000, 1, 1600, None), (8000, 2, 1600, None), (48000, 1, 480000, None),
    (7999, 1, 1600, 'rate'), (48001, 1, 1600, 'rate'), (16000, 0, 1600, 'channels'),
    (16000, 1, 0, 'empty'), (16000, 2, 1601, 'interleave'), (16000, 1, 160001, 'huge'),
], ids=['16k', '8k-stereo', '48k-10s', 'rate-low', 'rate-high', 'no-channels', 'empty',
        'odd-interleave', 'over-10s'])
def test_chunk_problem_names_the_reason(rate, channels, n, reason):
    assert chunk_problem(rate, channels, n, max_seconds=10.0) == reason


def test_to_mono_averages_interleaved_channels():
    left_right = np.array([1000, -1000, 2000, 0], dtype=np.int16)
    assert to_mono(left_right, 2).tolist() == [0.0, 1000 / 32768]


@pytest.mark.parametrize('rate', [8000, 22050, 44100, 48000])
def test_resample_keeps_duration_and_pitch(rate):
    t = np.arange(rate) / rate
    y = resample(np.sin(2 * np.pi * 440 * t).astype(np.float32), rate)
    assert len(y) == 16000 and y.dtype == np.float32
    spectrum = np.abs(np.fft.rfft(y))
    assert int(np.argmax(spectrum)) == 440  # 1 s at 16 kHz: bin k is k Hz


def test_sample_time_is_exact_integer_nanoseconds():
    anchor = 1_700_000_000 * NS + 123
    assert sample_time_ns(anchor, 44100, 44100) == anchor + NS
    assert sample_time_ns(anchor, 1, 44100) == anchor + 22675  # floor(1e9 / 44100)
    assert sample_time_ns(anchor, 3, 48000) == anchor + 62500


def test_sample_clock_counts_samples_and_reanchors_on_drift():
    clock = SampleClock(16000, max_drift=0.1)
    first = clock.stamp(10 * NS, 800)
    assert first == 10 * NS - 50_000_000
    # jittered arrival: the stamp follows the sample count, not the wall clock
    assert clock.stamp(10 * NS + 53_000_000, 800) == first + 50_000_000
    assert clock.stamp(20 * NS, 800) == 20 * NS - 50_000_000  # 10 s of drift: re-anchored


def test_wav_round_trip(tmp_path):
    samples = np.array([0, 1, -1, 32767, -32768, 5], dtype=np.int16)
    path = write_wav(tmp_path / 'x.wav', samples, 22050, 2)
    data, rate, channels = read_wav(path)
    assert data.tolist() == samples.tolist() and rate == 22050 and channels == 2


def test_read_wav_refuses_non_wav(tmp_path):
    (tmp_path / 'x.wav').write_bytes(b'not a wav file at all')
    with pytest.raises(ValueError, match='not a PCM WAV'):
        read_wav(tmp_path / 'x.wav')


def test_add_noise_hits_the_snr():
    rng = np.random.default_rng(0)
    x = np.where(np.arange(32000) < 16000, 0.0, 0.1 * np.sin(np.arange(32000))).astype(np.float32)
    noisy = add_noise(x, 10.0, rng)
    noise = noisy - x
    assert 10 * np.log10(speech_power(x) / np.mean(noise ** 2)) == pytest.approx(10.0, abs=0.1)


def test_word_errors_and_activity_words():
    from avar_ros.core.activities import ActivityClass
    from avar_ros.core.speech.evaluation import names_activity, word_error_rate, word_errors
    assert word_errors('let me chop the onions', 'Let me chop the onion.') == 1
    assert word_errors('stir it', 'I stir it now') == 2
    assert word_error_rate(['a b c d', 'e f'], ['a b c d', 'e']) == pytest.approx(1 / 6)
    cut = ActivityClass('cut', 'cut', ('chop', 'slice'))
    assert names_activity("I'm slicing the bread.", cut)
    assert names_activity('He chopped it', cut) and not names_activity('a shortcut', cut)
