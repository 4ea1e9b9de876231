"""Fusion training on toy vectors: it learns which source to trust, and the audio temperature."""
import numpy as np
import pytest

from avar_ros.core.fusion.training import audio_probabilities, evaluate, train_fusion

LABELS = ('sweep', 'wipe', 'cut', 'stir')
C = len(LABELS)


def answers(y, accuracy, rng):
    """Return what a toy source says: y with probability `accuracy`, else another class."""
    right = rng.random(len(y)) < accuracy
    return np.where(right, y, (y + rng.integers(1, C, len(y))) % C), right


def toy_vision(y, accuracy, rng):
    """Toy probabilities peaked on the answer; right answers surer (0.6-0.95) than wrong ones."""
    answer, right = answers(y, accuracy, rng)
    peak = np.where(right, rng.uniform(0.6, 0.95, len(y)), rng.uniform(0.3, 0.6, len(y)))
    p = np.repeat(((1 - peak) / (C - 1))[:, None], C, axis=1)
    p[np.arange(len(y)), answer] = peak
    return p


def toy_similarities(y, accuracy, rng):
    """Toy cosine similarities: the answer's stands out, by more when it is right."""
    answer, right = answers(y, accuracy, rng)
    sims = rng.uniform(0.0, 0.3, (len(y), C))
    sims[np.arange(len(y)), answer] += np.where(right, rng.uniform(0.2, 0.5, len(y)),
                                                rng.uniform(0.05, 0.2, len(y)))
    return sims


def toy_samples(n, vision_accuracy, audio_accuracy, seed):
    """Synthetic toy samples: (y, p_vision, similarities, has_speech)."""
    rng = np.random.default_rng(seed)
    y = rng.integers(0, C, n)
    return (y, toy_vision(y, vision_accuracy, rng), toy_similarities(y, audio_accuracy, rng),
            np.ones(n, bool))


def accuracy(model, y, p_v, sims, speech):
    p_a = audio_probabilities(sims, speech, model.audio_temperature)
    return evaluate(y, model.fuse(p_v, p_a), LABELS)['accuracy']


@pytest.mark.parametrize('vision_accuracy, audio_accuracy', [(0.95, 0.4), (0.4, 0.95)],
                         ids=['vision-reliable', 'audio-reliable'])
def test_training_learns_to_trust_the_reliable_source(vision_accuracy, audio_accuracy):
    samples = toy_samples(600, vision_accuracy, audio_accuracy, seed=1)
    model, history = train_fusion(LABELS, samples[1], samples[2], samples[3], samples[0],
                                  epochs=60)
    assert history[-1] < history[0]
    reliable, other = (model.w_vision, model.w_audio) if vision_accuracy > audio_accuracy \
        else (model.w_audio, model.w_vision)
    assert reliable.mean() > other.mean()
    y, p_v, sims, speech = toy_samples(400, vision_accuracy, audio_accuracy, seed=2)
    best_single = max(evaluate(y, p_v, LABELS)['accuracy'],
                      evaluate(y, audio_probabilities(sims, speech, 0.05), LABELS)['accuracy'])
    assert accuracy(model, y, p_v, sims, speech) >= best_single - 0.02


def test_weights_stay_positive_and_shrink_toward_one_weight_per_source():
    samples = toy_samples(400, 0.95, 0.4, seed=7)
    free, _ = train_fusion(LABELS, *samples[1:], samples[0], epochs=20, shrinkage=0.0)
    pulled, _ = train_fusion(LABELS, *samples[1:], samples[0], epochs=20, shrinkage=1e3)
    for model in (free, pulled):
        assert np.all(model.w_audio > 0) and np.all(model.w_vision > 0)
    assert np.ptp(pulled.w_audio) < 0.2 * np.ptp(free.w_audio)
    assert np.ptp(pulled.w_vision) < 0.2 * np.ptp(free.w_vision)


def test_fusion_beats_both_sources_when_they_err_independently():
    samples = toy_samples(800, 0.75, 0.75, seed=3)
    model, _ = train_fusion(LABELS, samples[1], samples[2], samples[3], samples[0], epochs=40)
    y, p_v, sims, speech = toy_samples(600, 0.75, 0.75, seed=4)
    assert accuracy(model, y, p_v, sims, speech) > evaluate(y, p_v, LABELS)['accuracy'] + 0.05


def test_training_with_silent_samples_still_answers_from_vision():
    y, p_v, sims, speech = toy_samples(400, 0.9, 0.9, seed=5)
    speech[::2] = False
    model, _ = train_fusion(LABELS, p_v, sims, speech, y, epochs=30)
    silent = model.fuse(p_v[::2])
    np.testing.assert_array_equal(silent.argmax(axis=1), p_v[::2].argmax(axis=1))


def test_temperature_is_learnt_from_the_fused_loss():
    samples = toy_samples(800, 0.6, 0.95, seed=6)
    flat, _ = train_fusion(LABELS, *samples[1:], samples[0], audio_temperature=1.0,
                           fit_temperature=False, epochs=30)
    learnt, _ = train_fusion(LABELS, *samples[1:], samples[0], audio_temperature=1.0, epochs=50)
    assert flat.audio_temperature == 1.0
    assert learnt.audio_temperature < 0.5  # a plain softmax of cosines is too flat to help
    test = toy_samples(600, 0.6, 0.95, seed=7)
    assert accuracy(learnt, *test) > accuracy(flat, *test)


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
    assert result['nll'] == pytest.approx(-np.log([0.9, 1e-12, 1.0]).mean())


def test_training_on_unsure_transcripts_uses_the_confidence():
    rng = np.random.default_rng(8)
    y, p_v, sims, speech = toy_samples(800, 0.7, 0.95, seed=8)
    confidence = np.where(rng.random(len(y)) < 0.5, rng.uniform(0.2, 0.9, len(y)), 1.0)
    misheard = rng.random(len(y)) >= confidence
    sims[misheard] = sims[misheard][:, ::-1]  # an unsure transcript is sometimes wrong
    model, history = train_fusion(LABELS, p_v, sims, speech, y, epochs=30,
                                  confidence=confidence)
    assert history[-1] < history[0]
    weighed = audio_probabilities(sims, speech, 0.1, confidence)
    plain = audio_probabilities(sims, speech, 0.1)
    c = confidence[:, None]
    np.testing.assert_allclose(weighed, c * plain + (1 - c) / C)
    sure = model.fuse(p_v, audio_probabilities(sims, speech, model.audio_temperature, confidence))
    blind = model.fuse(p_v, audio_probabilities(sims, speech, model.audio_temperature))
    assert evaluate(y, sure, LABELS)['nll'] < evaluate(y, blind, LABELS)['nll']
