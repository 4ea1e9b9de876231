"""The audio classifier with the real offline fastText model, on a tiny hand-checked set."""
import numpy as np
import pytest

from avar_ros.core.activities import UNKNOWN, load_activities
from avar_ros.core.audio.classifier import (AudioClassifier, one_slip, softmax,
                                            weigh_by_confidence)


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


def test_an_unsure_transcript_moves_the_answer_towards_uniform(classifier):
    sure = classifier.classify('stir the soup please').prediction
    unsure = classifier.classify('stir the soup please', confidence=0.4).prediction
    c = len(sure.labels)
    np.testing.assert_allclose(unsure.probabilities, 0.4 * sure.probabilities + 0.6 / c)
    assert unsure.label == sure.label == 'stir'
    assert unsure.confidence == pytest.approx(0.4 * sure.confidence + 0.6 / c)


@pytest.mark.parametrize('confidence,used', [(float('nan'), 1.0), (1.5, 1.0), (-0.5, 0.0)],
                         ids=['nan-is-unknown', 'above-one', 'negative'])
def test_an_invalid_confidence_is_noted_and_clipped(classifier, confidence, used):
    sure = classifier.classify('stir the soup please').prediction
    result = classifier.classify('stir the soup please', confidence=confidence)
    assert result.notes == ('invalid_confidence',)
    np.testing.assert_allclose(result.prediction.probabilities,
                               weigh_by_confidence(sure.probabilities, used))


def test_weigh_by_confidence_serves_numpy_and_torch_alike():
    import torch
    p = np.array([[0.7, 0.2, 0.1], [0.1, 0.1, 0.8]])
    c = np.array([[1.0], [0.25]])
    expected = [[0.7, 0.2, 0.1], [0.25 * 0.1 + 0.25, 0.25 * 0.1 + 0.25, 0.25 * 0.8 + 0.25]]
    np.testing.assert_allclose(weigh_by_confidence(p, c), expected)
    np.testing.assert_allclose(weigh_by_confidence(torch.tensor(p), torch.tensor(c)).numpy(),
                               expected)


def test_the_default_temperature_is_the_fusion_models_one(vectors):
    from avar_ros.core.fusion.model import DEFAULT_AUDIO_TEMPERATURE, FusionModel
    assert AudioClassifier(vectors, load_activities()).temperature == DEFAULT_AUDIO_TEMPERATURE
    assert FusionModel.unit(['a', 'b']).audio_temperature == DEFAULT_AUDIO_TEMPERATURE


CLASS_WORD_ELSEWHERE = [  # noisy transcripts: the parse's main verb names no class
    ('Alright, type a gun, dice, and miss in.', 'type', 'dice', 'cut'),
    ("I'm not calling on needing sweeping.", 'call', 'sweep', 'sweep'),
    ('Rise, Rise, Rise, Please stir and rethink here first.', 'rise', 'stir', 'stir'),
    ('I typed it and then peeled', 'type', 'peel', 'peel'),
]


@pytest.mark.parametrize('text,main_verb,verb,label', CLASS_WORD_ELSEWHERE,
                         ids=[t for t, *_ in CLASS_WORD_ELSEWHERE])
def test_a_class_word_anywhere_beats_a_main_verb_of_no_class(classifier, text, main_verb, verb,
                                                             label):
    assert classifier.extractor.extract(text).verb == main_verb
    result = classifier.classify(text)
    assert (result.verb, result.prediction.label) == (verb, label)


@pytest.mark.parametrize('text', ['I bought a bread roll', 'is the food processor clean',
                                  'my skin is dry today', 'I love this cake mix'])
def test_a_class_word_in_a_noun_phrase_names_no_activity(classifier, text):
    result = classifier.classify(text)
    assert result.prediction is None or result.prediction.label == UNKNOWN


def test_a_listed_main_verb_is_kept_over_a_later_class_word(classifier):
    assert classifier.classify('I cut the bread and then wipe the table').verb == 'cut'


@pytest.mark.parametrize('typed,word,slip', [
    ('stirr', 'stir', True), ('wisk', 'whisk', True), ('wpie', 'wipe', True),
    ('sweap', 'sweep', True), ('pel', 'peel', True), ('stir', 'stir', False),
    ('cit', 'cut', False), ('stirrr', 'stir', False), ('peal', 'peeler', False),
    ('mxi', 'mix', True), ('mox', 'mix', False), ('ct', 'cut', False)])
def test_one_slip_is_one_letter_added_dropped_changed_or_swapped(typed, word, slip):
    assert one_slip(typed, word) is slip


@pytest.mark.parametrize('text,label', [('please wpie the shelf', 'wipe'),
                                        ('now mixx it all up', 'mix'),
                                        ('srtir it now', 'stir')])
def test_a_typing_slip_of_a_class_word_names_its_class(classifier, text, label):
    result = classifier.classify(text)
    assert result.prediction.label == label


@pytest.mark.parametrize('text', ['the bells peal at noon', 'the iced buns are lovely'])
def test_a_real_word_near_a_class_word_is_no_slip(classifier, text):
    result = classifier.classify(text)  # "iced": a form of "ice" spaCy tags as an adjective
    assert result.prediction is None or result.prediction.label == UNKNOWN
