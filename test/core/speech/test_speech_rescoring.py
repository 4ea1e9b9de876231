"""Rescoring: phonetic keys, verb forms, rewrites, and Whisper's second look at real audio."""
import numpy as np
import pytest

from avar_ros.core.speech.audio import resample
from avar_ros.core.speech.recogniser import build_prompt, WhisperRecogniser
from avar_ros.core.speech.rescoring import (
    activity_forms, candidates, inflected_like, names_a_form, phonetic_key, similarity,
    slot_rewrites)
from avar_ros.core.speech.synthesis import speak, Voice


@pytest.mark.parametrize('word, key', [
    ('peel', 'pal'), ('feel', 'fal'), ('knead', 'knad'), ('polished', 'palaSad'),
    ('chopping', 'CapaN'), ('Dice!', 'daka'), ('phone', 'fana'), ('', '')])
def test_phonetic_key_keeps_consonant_sounds_and_merges_vowels(word, key):
    assert phonetic_key(word) == key


def test_similarity_is_one_for_alike_sounds_and_falls_with_edits():
    assert similarity('fone', 'phone') == 1.0
    assert similarity('feel', 'peel') == pytest.approx(2 / 3)
    assert similarity('punished', 'polished') == pytest.approx(6 / 7)
    assert similarity('table', 'peel') == pytest.approx(0.4)
    assert similarity('window', 'peel') == pytest.approx(1 / 6)


def test_activity_forms_map_every_form_to_its_word():
    forms = activity_forms([('stir', ()), ('cut', ('chop',)), ('knead', ('work the dough',))])
    assert forms['stirring'] == 'stir' and forms['stirred'] == 'stir'
    assert forms['cut'] == 'cut' and forms['chopped'] == 'chop'
    assert forms['working the dough'] == 'work the dough' and forms['kneads'] == 'knead'
    assert activity_forms([]) == {}


def test_names_a_form_matches_whole_words_only():
    forms = activity_forms([('peel', ()), ('work the dough', ())])
    assert names_a_form('Now I peeled it.', forms)
    assert names_a_form("I'm working the dough", forms)
    assert not names_a_form('The peeler is here', forms)
    assert not names_a_form('', forms)


def test_candidates_replace_a_word_or_two_by_a_form_that_sounds_alike():
    # function words ("Well", "a", "and") are never replaced
    forms = activity_forms([('peel', ()), ('dice', ()), ('stir', ())])
    assert candidates('Well, a good deal.', forms, 0.5, 4) == [
        'Well, a good peel.', 'Well, a good peels.', 'Well, a good dice.']
    assert candidates('I begin to nice it', forms, 0.5, 2) == ['I begin to dice it',
                                                               'I begin to dices it']
    assert candidates('and ice', forms, 0.6, 3) == ['and dice', 'and dices', 'and dicing']
    assert candidates('hello robot', forms, 0.9, 10) == []
    assert candidates('', forms) == []


@pytest.mark.parametrize('heard, word, form', [
    ('turning', 'stir', 'stirring'), ('turned', 'stir', 'stirred'), ('turns', 'stir', 'stirs'),
    ('turn', 'stir', 'stir'), ('miss', 'mix', 'mix'), ('went', 'sweep', 'sweep'),
    ('swept', 'peel', 'peel'), ('leaving', 'work the dough', 'working the dough')])
def test_inflected_like_follows_the_ending_of_the_word_heard(heard, word, form):
    assert inflected_like(heard, word) == form


def test_slot_rewrites_put_every_activity_word_in_each_verb_slot():
    # a discourse marker ("Okay", "Right") is no verb slot; "I've" is a verb cue
    forms = activity_forms([('stir', ()), ('peel', ('skin',))])
    assert slot_rewrites('I want to just turn the pot.', forms) == [
        'I peel to just turn the pot.', 'I skin to just turn the pot.',
        'I stir to just turn the pot.', 'I want to just peel the pot.',
        'I want to just skin the pot.', 'I want to just stir the pot.']
    assert slot_rewrites('Okay, he turns it', forms) == [
        'Okay, he peels it', 'Okay, he skins it', 'Okay, he stirs it']
    assert slot_rewrites("Right, I've turned it", forms) == [
        "Right, I've peeled it", "Right, I've skinned it", "Right, I've stirred it"]
    assert slot_rewrites('I will stir it', forms) == ['I will peel it', 'I will skin it']
    assert slot_rewrites('to you', forms) == [] and slot_rewrites('', forms) == []


@pytest.fixture(scope='module')
def knead_recogniser():
    words = [('sweep', ()), ('knead', ())]
    return WhisperRecogniser(prompt=build_prompt(words), words=words)


def spoken_without_rescoring(recogniser, text, voice):
    """Speak `text`; return (audio, its transcript without rescoring, the rescored count).

    Rescoring is switched back on (margin 6) for the calls that follow.
    """
    samples, rate = speak(text, voice)
    audio = resample(samples.astype(np.float32) / 32768, rate)
    recogniser.rescore_margin = 0.0
    plain = recogniser.transcribe(audio)
    recogniser.rescore_margin = 6.0
    return audio, plain, recogniser.rescored


def test_rescoring_hears_an_enrolled_homophone(knead_recogniser):
    audio, plain, before = spoken_without_rescoring(knead_recogniser, 'I knead the dough',
                                                    Voice('en-gb', 140))
    second = knead_recogniser.transcribe(audio)
    assert 'need' in plain.text.lower().split()  # Whisper alone writes the common word
    assert 'knead' in second.text.lower() and knead_recogniser.rescored == before + 1
    assert 0.0 < second.confidence < plain.confidence
    deferred = knead_recogniser.transcribe(audio, second_look=False)
    assert deferred.text == plain.text and deferred.pending is not None
    assert knead_recogniser.second_look(deferred) == second
    assert knead_recogniser.second_look(second) is second  # nothing pending: unchanged


def test_rescoring_leaves_a_line_without_a_near_verb_alone(knead_recogniser):
    audio, plain, before = spoken_without_rescoring(
        knead_recogniser, 'where did I put the salt', Voice('en-us', 160))
    assert knead_recogniser.transcribe(audio) == plain and knead_recogniser.rescored == before
    assert plain.text.lower().startswith('where did i put')


def test_slot_rewrites_are_cut_to_the_likeliest_few_per_slot(knead_recogniser):
    audio, plain, _ = spoken_without_rescoring(knead_recogniser, 'I want to turn the pot',
                                               Voice('en-us', 160))
    pending = knead_recogniser.transcribe(audio, second_look=False).pending
    forms = activity_forms([('stir', ()), ('peel', ('skin',)), ('sweep', ()), ('knead', ())])
    rewrites = slot_rewrites(plain.text, forms)
    knead_recogniser.slot_candidates = 2
    try:
        kept = knead_recogniser._likely_in_slots(pending[0], pending[2], plain.text, rewrites)
    finally:
        knead_recogniser.slot_candidates = 3
    slots = len(rewrites) // 5
    assert slots >= 2 and len(kept) == 2 * slots and set(kept) <= set(rewrites)
    assert knead_recogniser._likely_in_slots(pending[0], pending[2], plain.text, []) == []
