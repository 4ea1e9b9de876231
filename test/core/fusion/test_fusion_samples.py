"""Aligned samples: lines drawn at given rates, classified; silence and rejects give p_a = 0."""
from types import SimpleNamespace

import numpy as np
import pytest

from avar_ros.core.activities import ActivityClass, Prediction, UNKNOWN
from avar_ros.core.data.spoken_lines import verb_forms
from avar_ros.core.fusion.samples import build_samples

ACTIVITIES = (ActivityClass('sweep', 'sweep'), ActivityClass('cut', 'cut'),
              ActivityClass('stir', 'stir'))
LABELS = [a.label for a in ACTIVITIES]


class KeywordClassifier:
    """A toy audio classifier: similarity 0.9 for a class one of whose verb forms is said."""

    def classify(self, text):
        words = set(text.split())
        sims = {a.label: (0.9 if words & set(verb_forms(a.verb).values()) else 0.1)
                for a in ACTIVITIES}
        if max(sims.values()) < 0.5:
            p = np.full(3, 1 / 3)
            return SimpleNamespace(prediction=Prediction(tuple(LABELS), p, UNKNOWN, 1 / 3),
                                   similarities=sims)
        best = max(sims, key=sims.get)
        return SimpleNamespace(prediction=Prediction(tuple(LABELS), np.eye(3)[LABELS.index(best)],
                                                     best, 1.0), similarities=sims)


def samples(rates, n=300, seed=0):
    y = np.random.default_rng(seed).integers(0, 3, n)
    return build_samples(y, np.eye(3)[y], ACTIVITIES, KeywordClassifier(),
                         np.random.default_rng(seed), rates)


def test_kinds_follow_the_rates():
    s = samples((0.25, 0.25, 0.25, 0.25), n=2000)
    shares = [np.mean(s.kind == k) for k in ('silent', 'right', 'neutral', 'wrong')]
    np.testing.assert_allclose(shares, 0.25, atol=0.04)


def test_right_and_wrong_lines_name_their_class():
    s = samples((0.0, 0.5, 0.0, 0.5))
    right, wrong = s.kind == 'right', s.kind == 'wrong'
    assert np.all(s.named[right] == s.y[right]) and np.all(s.named[wrong] != s.y[wrong])
    assert np.all(s.named >= 0)


def test_silence_and_rejected_lines_do_not_reach_the_fusion():
    s = samples((0.5, 0.0, 0.5, 0.0))
    assert not s.has_speech.any()
    silent = s.kind == 'silent'
    assert not s.similarities[silent].any() and all(t == '' for t, q in zip(s.texts, silent) if q)


def test_classified_speech_keeps_similarities_in_label_order():
    s = samples((0.0, 1.0, 0.0, 0.0), n=60)
    assert s.has_speech.all()
    assert np.all(s.similarities.argmax(axis=1) == s.y)


def test_rates_must_sum_to_one():
    with pytest.raises(ValueError, match='sum to 1'):
        samples((0.5, 0.5, 0.5, 0.0))


def test_unsure_lines_carry_their_confidence_and_are_sometimes_misheard():
    y = np.random.default_rng(1).integers(0, 3, 3000)
    s = build_samples(y, np.eye(3)[y], ACTIVITIES, KeywordClassifier(),
                      np.random.default_rng(1), (0.0, 1.0, 0.0, 0.0), unsure=0.5)
    unsure = s.confidence < 1.0
    assert 0.45 < unsure.mean() < 0.55
    assert s.confidence[unsure].min() >= 0.2 and s.confidence[unsure].max() <= 0.9
    heard = s.similarities.argmax(axis=1)
    assert np.all(heard[~unsure] == y[~unsure])
    wrong = np.mean(heard[unsure] != y[unsure])  # misheard 1 - c of the time, 2/3 of it wrong
    assert wrong == pytest.approx((1 - 0.55) * 2 / 3, abs=0.04)


def test_unsure_share_outside_zero_one_is_refused():
    with pytest.raises(ValueError, match='unsure'):
        build_samples(np.zeros(2, int), np.eye(3)[[0, 0]], ACTIVITIES, KeywordClassifier(),
                      np.random.default_rng(0), (1.0, 0.0, 0.0, 0.0), unsure=1.5)
