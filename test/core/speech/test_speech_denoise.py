"""Spectral subtraction: stationary noise goes down, the tone stays."""
import numpy as np

from avar_ros.core.speech.denoise import spectral_subtraction


def test_white_noise_is_reduced_and_the_tone_kept():
    rate = 16000
    t = np.arange(2 * rate) / rate
    tone = np.where((t > 0.5) & (t < 1.5), 0.1 * np.sin(2 * np.pi * 500 * t), 0.0)
    noise = np.random.default_rng(0).normal(0, 0.01, len(t))
    y = spectral_subtraction((tone + noise).astype(np.float32), rate)
    quiet = t < 0.4
    assert np.mean(y[quiet] ** 2) < 0.5 * np.mean(noise[quiet] ** 2)  # about -4 dB at alpha 1
    loud = (t > 0.6) & (t < 1.4)
    assert np.mean(y[loud] ** 2) / np.mean(tone[loud] ** 2) > 0.95
    assert y.dtype == np.float32 and len(y) == len(t)


def test_off_and_short_input_are_unchanged():
    x = np.random.default_rng(1).normal(0, 0.01, 16000).astype(np.float32)
    assert np.array_equal(spectral_subtraction(x, 16000, alpha=0.0), x)
    assert np.array_equal(spectral_subtraction(x[:100], 16000), x[:100])
