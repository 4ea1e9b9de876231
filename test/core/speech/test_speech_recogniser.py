"""The pinned Whisper model loads offline; the prompt comes from the class set; it hears a verb."""
import numpy as np
import pytest

from avar_ros.core.activities import load_activities
from avar_ros.core.speech.audio import resample
from avar_ros.core.speech.recogniser import (
    build_prompt, bundled_model_dir, check_bundled_model, drop_repeats, file_sha256,
    HYPOTHESES, MODEL_SHA256, NBEST_MARGIN, RESCORE_MARGIN, SECOND_LOOK_SPEED, WhisperRecogniser)
from avar_ros.core.speech.synthesis import speak, Voice


def test_bundled_model_matches_the_pinned_hash():
    assert file_sha256(bundled_model_dir() / 'model.bin') == MODEL_SHA256
    assert check_bundled_model() == bundled_model_dir()


def test_model_loads_offline_by_its_local_path(monkeypatch, recogniser):
    # no proxy, no hub: a download attempt would fail instead of silently succeeding
    monkeypatch.setenv('HTTPS_PROXY', 'http://127.0.0.1:9')
    monkeypatch.setenv('HTTP_PROXY', 'http://127.0.0.1:9')
    loaded = WhisperRecogniser(beam_size=1)
    assert loaded.model_dir == bundled_model_dir()


def test_a_changed_model_is_refused(tmp_path):
    (tmp_path / 'model.bin').write_bytes(b'not whisper')
    with pytest.raises(ValueError, match='sha256 differs'):
        WhisperRecogniser(str(tmp_path))


def test_missing_model_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match='no Whisper model'):
        WhisperRecogniser(str(tmp_path))


def test_prompt_lists_every_verb_and_synonym_once():
    activities = load_activities()
    prompt = build_prompt((a.verb, a.synonyms) for a in activities)
    assert prompt == ('Kitchen work: sweep, brush, wipe, clean, scrub, polish, cut, chop, slice, '
                      'dice, stir, roll, flatten, mix, whisk, blend, beat, peel, skin.')


def test_prompt_follows_an_enrolled_activity():
    prompt = build_prompt([('sweep', ()), ('knead', ('work the dough',)), ('sweep', ('brush',))])
    assert prompt == 'Kitchen work: sweep, knead, work the dough, brush.'
    assert build_prompt([]) == ''


@pytest.mark.parametrize('context_pad', [1.0, 0.0], ids=['short-context', 'full-30s-window'])
def test_recogniser_hears_the_verb_of_an_espeak_line(recogniser, context_pad):
    samples, rate = speak('let me chop the onions')
    recogniser.context_pad = context_pad
    try:
        result = recogniser.transcribe(resample(samples.astype(np.float32) / 32768, rate))
    finally:
        recogniser.context_pad = 1.0
    assert 'chop' in result.text.lower() and 0.3 < result.confidence <= 1.0


@pytest.mark.parametrize('text, kept', [
    ('Stir it. Stir it.', 'Stir it.'), ('Stir it. Stir it! Now.', 'Stir it. Now.'),
    ('Cut it. Peel it.', 'Cut it. Peel it.'), ('no punctuation', 'no punctuation'), ('', ''),
    ('Give everything here a quick slap, and give everything here a quick slap, and give',
     'Give everything here a quick slap, and'),
    ('I cut the bread and I cut the cheese', 'I cut the bread and I cut the cheese'),
])
def test_drop_repeats_keeps_one_of_each_repeated_sentence(text, kept):
    assert drop_repeats(text) == kept


def test_noise_alone_gives_no_text(recogniser):
    noise = np.random.default_rng(0).normal(0, 3e-4, 16000).astype(np.float32)
    assert recogniser.transcribe(noise).text == ''


@pytest.fixture(scope='module')
def kitchen_recogniser():
    words = [(a.verb, a.synonyms) for a in load_activities()]
    return WhisperRecogniser(prompt=build_prompt(words), words=words)


def test_a_later_hypothesis_naming_the_activity_is_taken_when_more_likely(kitchen_recogniser):
    recogniser = kitchen_recogniser
    samples, rate = speak('I will peel the potatoes', Voice('en-gb-scotland', 150))
    audio = resample(samples.astype(np.float32) / 32768, rate)
    recogniser.rescore_margin, recogniser.hypotheses = 0.0, 1
    try:
        best = recogniser.transcribe(audio)
        recogniser.hypotheses = 5
        before = recogniser.nbest_picked
        taken = recogniser.transcribe(audio)
        recogniser.nbest_margin = -1e9  # a margin no hypothesis meets: the best stays
        kept = recogniser.transcribe(audio)
    finally:
        recogniser.rescore_margin, recogniser.hypotheses = RESCORE_MARGIN, HYPOTHESES
        recogniser.nbest_margin = NBEST_MARGIN
    assert 'peel' not in best.text.lower()
    assert 'peel' in taken.text.lower() and recogniser.nbest_picked == before + 1
    assert kept.text == best.text and recogniser.nbest_picked == before + 1


def test_a_blas_limit_set_earlier_in_the_process_does_not_change_the_transcript(
        kitchen_recogniser):
    from threadpoolctl import threadpool_limits
    samples, rate = speak('I will peel the potatoes', Voice('en-gb-scotland', 150))
    audio = resample(samples.astype(np.float32) / 32768, rate)
    recogniser = kitchen_recogniser
    recogniser.rescore_margin, recogniser.hypotheses = 0.0, 1
    try:
        own = recogniser.transcribe(audio).text
        with threadpool_limits(limits=1, user_api='blas'):  # as a vision classifier sets it
            limited = recogniser.transcribe(audio).text
    finally:
        recogniser.rescore_margin, recogniser.hypotheses = RESCORE_MARGIN, HYPOTHESES
    assert limited == own  # one BLAS thread heard 'peel' where two heard 'be on'


def test_the_second_look_hears_a_fast_voice_again_played_slower(kitchen_recogniser):
    samples, rate = speak('right, next I skin everything here', Voice('en-us+f3', 180))
    audio = resample(samples.astype(np.float32) / 32768, rate)
    recogniser = kitchen_recogniser
    try:
        recogniser.second_look_speed = 0.0
        plain = recogniser.transcribe(audio)
        recogniser.second_look_speed = SECOND_LOOK_SPEED
        before = recogniser.rescored
        slower = recogniser.transcribe(audio)
    finally:
        recogniser.second_look_speed = SECOND_LOOK_SPEED
    assert 'skin' not in plain.text.lower()  # "Right, next I can everything here."
    assert 'skin' in slower.text.lower() and recogniser.rescored == before + 1
