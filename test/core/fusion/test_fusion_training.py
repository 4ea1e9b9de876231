"""Fusion training on toy vectors: it learns which source to trust; the audio temperature fit."""
import numpy as np
import pytest

from avar_ros.core.fusion.model import softmax
from avar_ros.core.fusion.training import (audio_nll, audio_probabilities, evaluate,
                                           fit_temperature, train_fusion)

LABELS = ('sweep', 'wipe', 'cut', 'stir')


def noisy_source(y, accuracy, rng):
    """Toy (synthetic) probabilities: peaked on y with probability `accuracy`, else on another.

    As with real classifiers, right answers tend to be surer (peak 0.6-0.95) than wrong ones
    (0.3-0.6).
    """
    n, c = len(y), len(LABELS)
    right = rng.random(n) < accuracy
    answer = np.where(right, y, (y + rng.integers(1, c, n)) % c)
    peak = np.where(right, rng.uniform(0.6, 0.95, n), rng.uniform(0.3, 0.6, n))
    p = np.repeat(((1 - peak) / (c - 1))[:, None], c, axis=1)
    p[np.arange(n), answer] = peak
    return p


def toy_samples(n, vision_accuracy, audio_accuracy, seed):
    rng = np.random.default_rng(seed)
    y = rng.integers(0, len(LABELS), n)
    return (y, noisy_source(y, vision_accuracy, rng),
            noisy_source(y, audio_accuracy, rng))


@pytest.mark.parametrize('vision_accuracy, audio_accuracy', [(0.95, 0.4), (0.4, 0.95)],
                         ids=['vision-reliable', 'audio-reliable'])
def test_training_learns_to_trust_the_reliable_source(vision_accuracy, audio_accuracy):
    y, p_v, p_a = toy_samples(600, vision_accuracy, audio_accuracy, seed=1)
    model, history = train_fusion(LABELS, p_v, p_a, y, audio_temperature=0.1, epochs=60)
    assert history[-1] < history[0]
    reliable, other = (model.w_vision, model.w_audio) if vision_accuracy > audio_accuracy \
        else (model.w_audio, model.w_vision)
    assert reliable.mean() > other.mean()
    y_test, pv_test, pa_test = toy_samples(400, vision_accuracy, audio_accuracy, seed=2)
    fused = evaluate(y_test, model.fuse(pv_test, pa_test), LABELS)['accuracy']
    best_single = max(evaluate(y_test, pv_test, LABELS)['accuracy'],
                      evaluate(y_test, pa_test, LABELS)['accuracy'])
    assert fused >= best_single - 0.02


def test_fusion_beats_both_sources_when_they_err_independently():
    y, p_v, p_a = toy_samples(800, 0.75, 0.75, seed=3)
    model, _ = train_fusion(LABELS, p_v, p_a, y, audio_temperature=0.1, epochs=40)
    y_t, pv_t, pa_t = toy_samples(600, 0.75, 0.75, seed=4)
    fused = evaluate(y_t, model.fuse(pv_t, pa_t), LABELS)['accuracy']
    assert fused > evaluate(y_t, pv_t, LABELS)['accuracy'] + 0.03


def test_training_with_silent_samples_still_answers_from_vision():
    y, p_v, p_a = toy_samples(400, 0.9, 0.9, seed=5)
    p_a[::2] = 0.0
    model, _ = train_fusion(LABELS, p_v, p_a, y, audio_temperature=0.1, epochs=30)
    silent = model.fuse(p_v[::2])
    np.testing.assert_array_equal(silent.argmax(axis=1), p_v[::2].argmax(axis=1))


def test_fit_temperature_recovers_generating_temperature():
    rng = np.random.default_rng(6)
    similarities = rng.uniform(-0.2, 0.6, size=(3000, len(LABELS)))
    named = np.array([rng.choice(len(LABELS), p=p) for p in softmax(similarities / 0.08)])
    assert fit_temperature(similarities, named) == pytest.approx(0.08, rel=0.15)
    fitted = fit_temperature(similarities, named)
    assert audio_nll(similarities, named, fitted) <= audio_nll(similarities, named, 0.5)


def test_audio_probabilities_are_zero_without_speech():
    similarities = np.array([[0.9, 0.1, 0.0, 0.2], [0.1, 0.8, 0.3, 0.0]])
    p = audio_probabilities(similarities, np.array([True, False]), 0.1)
    assert p[0].sum() == pytest.approx(1.0) and p[0].argmax() == 0
    assert not p[1].any()


def test_evaluate_counts_confusion_and_unanswered_as_wrong():
    y = np.array([0, 0, 1, 2])
    p = np.array([[0.9, 0.1, 0, 0], [0, 1.0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 0]])
    result = evaluate(y, p, LABELS)
    assert result['accuracy'] == 0.5
    assert result['confusion'][0] == [1, 1, 0, 0]
    assert result['per_class']['cut'] == 0.0
