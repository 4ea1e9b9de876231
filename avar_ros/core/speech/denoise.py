"""Spectral subtraction of stationary noise (fans, hum, white noise) before recognition.

The noise spectrum is the mean power of the quietest eighth of the utterance's STFT frames (the
endpointer keeps pre-roll and trailing pause around the speech, which is where they lie). Each
bin keeps sqrt(max(1 - alpha * noise / power, floor^2)) of its amplitude; the floor avoids the
"musical noise" of bins cut to zero. Measured on espeak-ng lines in white noise in docs/speech.md
(a gain on the test lines and on one tuning run, one line lost on another).
"""
import numpy as np

NPERSEG, NOVERLAP = 512, 384  # 32 ms windows, 8 ms hop at 16 kHz
QUIET_SHARE = 8  # the quietest 1/QUIET_SHARE of the frames estimate the noise


def spectral_subtraction(x: np.ndarray, rate: int, alpha: float = 1.0,
                         floor: float = 0.3) -> np.ndarray:
    """Return float32 `x` with its stationary noise subtracted (alpha = 0: unchanged).

    Args:
        x: mono float samples.
        rate: sample rate, Hz.
        alpha: over-subtraction factor (1 = subtract the estimated noise power once).
        floor: smallest amplitude gain of a bin, 0..1.
    """
    x = np.asarray(x, dtype=np.float32)
    if alpha <= 0 or len(x) < NPERSEG:
        return x
    from scipy.signal import istft, stft
    _, _, spectrum = stft(x, rate, nperseg=NPERSEG, noverlap=NOVERLAP)
    power = np.abs(spectrum) ** 2
    quiet = np.argsort(power.sum(axis=0))[:max(3, power.shape[1] // QUIET_SHARE)]
    noise = power[:, quiet].mean(axis=1, keepdims=True)
    gain = np.sqrt(np.maximum(1.0 - alpha * noise / np.maximum(power, 1e-20), floor ** 2))
    _, y = istft(gain * spectrum, rate, nperseg=NPERSEG, noverlap=NOVERLAP)
    return y[:len(x)].astype(np.float32)
