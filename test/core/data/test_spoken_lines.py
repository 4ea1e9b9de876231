"""Tests of the synthetic spoken lines."""
import re

import numpy as np
import pytest

from avar_ros.core.activities import ActivityClass, load_activities
from avar_ros.core.data import spoken_lines
from avar_ros.core.data.spoken_lines import (neutral_line, spoken_line, templates,
                                             utterance_set, verb_forms)

ACTIVITIES = load_activities()


def _words(activity):
    """Return every form of the activity's verb and synonyms."""
    return {form for verb in (activity.verb,) + activity.synonyms
            for form in verb_forms(verb).values()}


def _tokens(text):
    return set(re.findall(r"[a-z']+", text.lower()))


@pytest.mark.parametrize('verb, expected', [
    ('sweep', ('sweeps', 'sweeping', 'swept', 'swept')),
    ('stir', ('stirs', 'stirring', 'stirred', 'stirred')),
    ('wipe', ('wipes', 'wiping', 'wiped', 'wiped')),
    ('mix', ('mixes', 'mixing', 'mixed', 'mixed')),
    ('flatten', ('flattens', 'flattening', 'flattened', 'flattened')),
    ('beat', ('beats', 'beating', 'beat', 'beaten')),
    ('peel', ('peels', 'peeling', 'peeled', 'peeled')),
])
def test_verb_forms_inflect_regular_and_irregular_verbs(verb, expected):
    forms = verb_forms(verb)
    assert (forms['third'], forms['ing'], forms['past'], forms['part']) == expected


@pytest.mark.parametrize('activity', ACTIVITIES, ids=lambda a: a.label)
def test_spoken_line_names_its_activity_and_no_other(activity):
    rng = np.random.default_rng(0)
    others = set().union(*(_words(a) for a in ACTIVITIES if a.label != activity.label))
    for _ in range(200):
        tokens = _tokens(spoken_line(activity, rng))
        assert tokens & _words(activity)
        assert not tokens & (others - _words(activity))


def test_spoken_lines_are_varied_and_use_synonyms():
    rng = np.random.default_rng(1)
    cut = next(a for a in ACTIVITIES if a.label == 'cut')
    lines = [spoken_line(cut, rng) for _ in range(300)]
    assert len(set(lines)) > 250
    used = set().union(*(_tokens(line) for line in lines))
    for verb in (cut.verb,) + cut.synonyms:
        assert used & set(verb_forms(verb).values()), verb


def test_spoken_line_uses_verbs_of_an_unseen_class():
    activity = ActivityClass(label='grate', verb='grate', synonyms=('shred',))
    rng = np.random.default_rng(2)
    lines = [spoken_line(activity, rng) for _ in range(50)]
    assert all(_tokens(line) & _words(activity) for line in lines)


def test_neutral_lines_name_no_activity():
    rng = np.random.default_rng(3)
    every_form = set().union(*(_words(a) for a in ACTIVITIES))
    for _ in range(300):
        assert not _tokens(neutral_line(rng)) & every_form


def test_train_and_test_templates_are_disjoint_and_cover_all():
    train, test = set(templates('train')), set(templates('test'))
    assert train and test and not train & test
    assert train | test == set(templates('any'))


def test_utterance_set_is_deterministic_per_seed():
    assert utterance_set(ACTIVITIES, seed=4, per_class=5) == \
        utterance_set(ACTIVITIES, seed=4, per_class=5)
    assert utterance_set(ACTIVITIES, seed=4, per_class=5) != \
        utterance_set(ACTIVITIES, seed=5, per_class=5)


def test_utterance_set_has_per_class_counts_and_neutral_share():
    items = utterance_set(ACTIVITIES, seed=6, per_class=20, neutral_fraction=0.2)
    labels = [label for _, label in items]
    for activity in ACTIVITIES:
        assert labels.count(activity.label) == 20
    assert labels.count(None) == pytest.approx(0.2 * len(items), abs=1)


def test_held_out_set_uses_only_test_templates(monkeypatch):
    used = []
    original = spoken_lines._pick

    def spy(rng, options):
        choice = original(rng, options)
        if options in (templates('train'), templates('test'), templates('any')):
            used.append(options)
        return choice

    monkeypatch.setattr(spoken_lines, '_pick', spy)
    utterance_set(ACTIVITIES, seed=7, per_class=3)
    assert used and all(options == templates('test') for options in used)


def test_utterance_set_rejects_bad_neutral_fraction():
    with pytest.raises(ValueError, match='neutral_fraction'):
        utterance_set(ACTIVITIES, seed=0, neutral_fraction=1.0)


def test_unlisted_banks_share_no_word_or_template_and_name_no_class_word():
    from avar_ros.core.data.spoken_lines import _UNLISTED, _UNLISTED_TEMPLATES
    listed = {w for a in load_activities() for w in (a.verb, *a.synonyms)}
    for kind in ('verbs', 'tools', 'objects'):
        banks = [{w for words in _UNLISTED.values() for w in words[bank][kind]}
                 for bank in ('tune', 'report')]
        assert not banks[0] & banks[1], kind
        assert not set(_UNLISTED_TEMPLATES[kind]['tune']) & set(
            _UNLISTED_TEMPLATES[kind]['report'])
        assert not {part for w in banks[0] | banks[1] for part in w.split()} & listed, kind


def test_unlisted_set_is_seeded_and_covers_every_activity():
    from avar_ros.core.data.spoken_lines import unlisted_set
    activities = load_activities()
    lines = unlisted_set(activities, seed=3, per_class=10, bank='report')
    assert lines == unlisted_set(activities, seed=3, per_class=10, bank='report')
    assert sorted({label for _, label in lines}) == sorted(a.label for a in activities)
    assert len(lines) == 10 * len(activities)
    with pytest.raises(ValueError, match='bank'):
        unlisted_set(activities, seed=3, bank='test')
