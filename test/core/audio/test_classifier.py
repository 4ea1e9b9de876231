"""The audio classifier with the real offline fastText model, on a tiny hand-checked set."""
import numpy as np
import pytest

from avar_ros.core.activities import UNKNOWN, load_activities
from avar_ros.core.audio.classifier import AudioClassifier, softmax


@pytest.fixture(scope='module')
def classifier(vectors):
    return AudioClassifier(vectors, load_activities(), temperature=0.05, min_similarity=0.5)


HAND_CHECKED = [
    ('I am going to sweep the kitchen', 'sweep'),
    ("I'm wiping the table", 'wipe'),
    ('let me chop the onions', 'cut'),  # synonym of cut
    ('stir the soup please', 'stir'),
    ('I need to roll out the dough', 'roll'),
    ('I want to whisk the eggs', 'mix'),  # synonym of mix
    ('time for some peeling', 'peel'),
]


@pytest.mark.parametrize('text,label', HAND_CHECKED, ids=[t for t, _ in HAND_CHECKED])
def test_hand_checked_utterances_get_their_activity(classifier, text, label):
    result = classifier.classify(text)
    assert result.prediction.label == label
    assert result.similarities[label] == max(result.similarities.values())


def test_probabilities_cover_every_class_and_sum_to_one(classifier):
    prediction = classifier.classify('I am cutting the bread').prediction
    assert prediction.labels == tuple(a.label for a in load_activities())
    assert prediction.probabilities.sum() == pytest.approx(1.0)
    assert prediction.confidence == pytest.approx(prediction.probabilities.max())


def test_a_verb_like_no_class_is_unknown(classifier):
    result = classifier.classify('I am reading the newspaper')
    assert result.verb == 'read'
    assert result.prediction.label == UNKNOWN
    assert max(result.similarities.values()) < classifier.min_similarity


def test_no_verb_gives_no_prediction(classifier):
    result = classifier.classify('where is the salt')
    assert result.prediction is None and result.reason == 'no_verb'


@pytest.mark.parametrize('text,reason', [('', 'empty'), ('   \n\t', 'empty'),
                                         ('\U0001F373\U0001F44D', 'no_words'),
                                         ('Ich schneide die Zwiebeln', 'not_english')])
def test_text_without_evidence_names_the_reason(classifier, text, reason):
    result = classifier.classify(text)
    assert result.prediction is None and result.reason == reason


def test_replacement_characters_are_dropped_and_noted(classifier):
    result = classifier.classify('I am going to \ufffd\ufffd sweep the floor')
    assert result.notes == ('invalid_utf8',)
    assert result.prediction.label == 'sweep'


def test_megabyte_text_is_cut_to_max_chars(classifier):
    result = classifier.classify('let me peel the apple ' + 'blah ' * 200_000)
    assert 'truncated' in result.notes
    assert result.prediction.label == 'peel'


def test_lower_temperature_sharpens_without_changing_the_answer(vectors):
    activities = load_activities()
    answers = []
    for temperature in (1.0, 0.1, 0.02):
        c = AudioClassifier(vectors, activities, temperature=temperature, min_similarity=0.0)
        answers.append(c.classify('I will scrub the counter').prediction)
    confidences = [p.confidence for p in answers]
    assert confidences[0] < confidences[1] < confidences[2]
    assert len({p.label for p in answers}) == 1
    assert np.ptp(answers[0].probabilities) < 0.2  # T = 1: cosines give a nearly flat softmax


def test_softmax_is_shift_invariant_and_stable():
    x = np.array([0.2, 0.9, -0.3])
    assert softmax(x, 0.01) == pytest.approx(softmax(x + 100.0, 0.01))
    assert np.isfinite(softmax(np.array([1e6, 0.0]), 1e-6)).all()


def test_synonyms_count_through_the_max_over_a_class(vectors):
    activities = load_activities()
    with_synonyms = AudioClassifier(vectors, activities, min_similarity=0.0)
    without = AudioClassifier(vectors, activities, min_similarity=0.0, use_synonyms=False)
    cut = with_synonyms.labels.index('cut')
    assert with_synonyms.similarities('chop')[cut] == pytest.approx(1.0, abs=1e-6)
    assert without.similarities('chop')[cut] < 1.0 - 1e-3


def test_non_positive_temperature_is_refused(vectors):
    with pytest.raises(ValueError, match='temperature'):
        AudioClassifier(vectors, load_activities(), temperature=0.0)
