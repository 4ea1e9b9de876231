"""WordNet cues: the offline reader, the cue tables, and the classifier's use of them."""
import numpy as np
import pytest

from avar_ros.core.activities import ActivityClass, load_activities, UNKNOWN
from avar_ros.core.audio.classifier import AudioClassifier, listed_nouns
from avar_ros.core.audio.wordnet import (default_cache, LISTED_DECAY, LISTED_OBJECT, LISTED_TOOL,
                                         listed_gloss_scores, listed_noun_scores, noun_scores,
                                         open_wordnet, WordNetCues)

ACTIVITIES = load_activities()
LABELS = [a.label for a in ACTIVITIES]


@pytest.fixture(scope='module')
def cues():
    return WordNetCues.load(ACTIVITIES)


@pytest.fixture(scope='module')
def classifier(vectors, cues):
    return AudioClassifier(vectors, ACTIVITIES, cues=cues)


def best(scores):
    return LABELS[int(scores.argmax())]


def test_the_debian_wordnet_reads_offline_with_its_hierarchy():
    wn = open_wordnet(default_cache())
    assert wn.synsets('julienne', 'v')[0].hypernyms()[0].name() == 'cut.v.01'
    assert wn.synsets('sponge', 'v')[0].hypernyms()[0].name() == 'wipe.v.01'
    assert wn.synsets('swab', 'v')[0].hypernyms()[0].name() == 'wipe_up.v.01'


@pytest.mark.parametrize('verb, label', [('julienne', 'cut'), ('mince', 'cut'), ('carve', 'cut'),
                                         ('sponge', 'wipe'), ('towel', 'wipe'), ('whip', 'mix'),
                                         ('pare', 'peel'), ('mop', 'wipe')])
def test_manners_of_an_activity_score_with_it(cues, verb, label):
    assert best(cues.verb(verb)) == label and cues.verb(verb).max() > 0.56


@pytest.mark.parametrize('noun, label', [('broom', 'sweep'), ('rolling_pin', 'roll'),
                                         ('chopping_board', 'cut'), ('peeler', 'peel'),
                                         ('blender', 'mix'), ('dough', 'roll')])
def test_tools_and_objects_score_with_their_activity(cues, noun, label):
    assert best(cues.noun([noun])) == label


def test_the_compound_is_looked_up_before_its_head(cues):
    assert np.array_equal(cues.noun(['bread_knife', 'knife']), cues.noun(['bread_knife']))
    assert not np.array_equal(cues.noun(['bread_knife']), cues.noun(['knife']))
    assert np.array_equal(cues.noun(['no_such_thing', 'peeler']), cues.noun(['peeler']))
    assert cues.noun(['zqxv']) is None and cues.verb('zqxv') is None


@pytest.mark.parametrize('noun, label', [('filth', 'wipe'), ('grime', 'wipe')])
def test_words_wordnet_does_not_link_score_by_dictionary_association(cues, noun, label):
    wn = open_wordnet(default_cache())
    owner = {w: a.label for a in ACTIVITIES for w in (a.verb, *a.synonyms)}
    assert not noun_scores(wn, noun, owner, {w[:3] for w in owner})  # no WordNet path
    assert best(cues.noun([noun])) == label


def test_foods_take_no_dictionary_association(cues):
    for noun in ('lemon', 'prawn', 'onion'):  # "squeeze the lemon", "thaw the prawns"
        assert noun in cues.foods and cues.noun([noun]) is None, noun
    assert best(cues.noun(['minestrone'])) == 'stir'  # a kind of a listed object still counts


def test_things_no_activity_works_on_take_no_dictionary_association(cues):
    # no physical thing first (music, a tap: a gentle blow), or worn, sat at, a machine
    for noun in ('music', 'jazz', 'tap', 'glove', 'chair', 'fridge'):
        assert cues.noun([noun]) is None, noun
    for noun, label in (('tablecloth', 'wipe'), ('layer', 'peel')):  # things that still do
        assert best(cues.noun([noun])) == label


def test_association_with_a_class_stays_low_for_everyday_verbs(cues):
    for verb in ('read', 'think', 'buy', 'ring', 'wait'):
        scores = cues.verb(verb)
        assert scores is None or scores.max() < 0.5, (verb, scores)


def test_a_verb_whose_tagged_uses_are_mostly_one_sense_takes_no_association(cues):
    for verb in ('roast', 'bake', 'toast'):  # "toast" beside "slice" in the dictionaries
        scores = cues.verb(verb)
        assert scores is None or scores.max() < 0.5, (verb, scores)


def test_a_gloss_names_no_class_after_a_negation_and_a_derived_noun_names_its_verb(cues):
    # fold: "incorporate a food ingredient into a mixture by ... turning it over without
    # stirring or beating": a mixture, no stirring
    assert best(cues.verb('fold')) == 'mix' and cues.verb('fold')[LABELS.index('stir')] == 0


def test_senses_of_feeling_or_thought_relate_a_verb_to_no_class(cues):
    assert cues.verb('heat') is None  # "heat: arouse or excite feelings" shares stir_up
    assert best(cues.verb('mince')) == 'cut'  # "make less severe" first, then "cut small"


def test_placing_and_handing_over_are_not_acting_on_a_thing(cues):
    assert not any(cues.acts_on_things(v) for v in ('put', 'hand', 'pass', 'bring', 'forget',
                                                    'carry', 'walk', 'want', 'love', 'buy'))
    assert all(cues.acts_on_things(v) for v in ('knead', 'mop', 'push', 'pull', 'shell', 'twirl'))


def test_listed_tools_and_objects_and_their_kinds_score_with_their_activity(cues):
    wn = open_wordnet(default_cache())
    found = listed_noun_scores(wn, {'cut': {'tools': ['knife'], 'objects': ['wedge']}})
    assert found['knife'] == {'cut': LISTED_TOOL} and found['wedge'] == {'cut': LISTED_OBJECT}
    assert found['cleaver'] == {'cut': round(LISTED_TOOL * LISTED_DECAY, 3)}  # a kind of knife
    for noun, label in (('cleaver', 'cut'), ('minestrone', 'stir'), ('dust', 'sweep'),
                        ('spatula', 'stir'), ('fondant', 'roll'), ('rind', 'peel')):
        assert best(cues.noun([noun])) == label, noun
    assert np.count_nonzero(cues.noun(['dust'])) == 1  # the list outranks the dictionary


def test_verbs_whose_gloss_removes_a_listed_object_or_uses_a_listed_tool_score_with_it(cues):
    wn = open_wordnet(default_cache())
    found = listed_gloss_scores(wn, {'peel': {'objects': ['husk']}, 'cut': {'tools': ['knife']},
                                     'sweep': {'objects': ['crumb']}})
    assert found['husk'] == {'peel': 0.7} and found['knife'] == {'cut': 0.7}
    assert 'bread' not in found  # "cover with crumbs": the object is not removed
    assert best(cues.verb('shell')) == 'peel' and best(cues.verb('degrease')) == 'wipe'


def test_listed_nouns_serve_words_wordnet_lacks_in_both_numbers():
    table = listed_nouns([ActivityClass('wipe', 'wipe', tools=('kitchen roll',),
                                        objects=('worktop',)),
                          ActivityClass('grate', 'grate')])  # enrolled: only a verb
    assert table['worktops'].tolist() == [np.float32(LISTED_OBJECT), 0.0]
    assert table['kitchen_roll'].tolist() == [np.float32(LISTED_TOOL), 0.0]
    assert set(table) == {'worktop', 'worktops', 'kitchen_roll', 'kitchen_rolls'}


def test_a_verb_wordnet_knows_scores_by_wordnet_alone(vectors, cues, classifier):
    cosine = AudioClassifier(vectors, ACTIVITIES).similarities
    wordnet = cues.verb('sing')
    wordnet = np.zeros(len(LABELS)) if wordnet is None else wordnet
    assert np.array_equal(classifier.similarities('sing'), wordnet)
    assert (cosine('sing') > wordnet + 0.1).any()  # the cosine would say more
    assert not cues.knows_verb('zqxv')
    assert np.array_equal(classifier.similarities('zqxv'), cosine('zqxv'))


UNLISTED = [
    ('I will julienne the carrots', 'cut', None),
    ('sponge the counter please', 'wipe', None),
    ('let me use the rolling pin on the dough', 'roll', 'rolling_pin'),
    ("I'm busy with the broom", 'sweep', 'broom'),
    ('I am working with the peeler', 'peel', 'peeler'),
    ('mop the floor with the sponge', 'wipe', None),
    ("I'm working on the crumbs", 'sweep', 'crumb'),
    ('let me twirl the spoon in the soup', 'stir', 'spoon'),  # twirl turns it: the tool decides
    ('time for the peeling knife', 'peel', 'peeling_knife'),  # no WordNet compound, a class word
    ("I'm busy with the balloon whisk", 'mix', 'balloon_whisk'),  # not WordNet's whisk, a broom
    ('pushing the broom around the kitchen', 'sweep', 'broom'),
    ('wash down the worktop', 'wipe', None),  # not in WordNet: the activities list has it
    ("now the chef's knife", 'cut', 'knife'),
]


@pytest.mark.parametrize('text, label, cue', UNLISTED, ids=[t for t, _, _ in UNLISTED])
def test_lines_naming_no_listed_verb_get_their_activity(classifier, text, label, cue):
    result = classifier.classify(text)
    assert result.prediction.label == label and result.cue == cue


def test_give_x_a_once_over_works_on_x_with_its_tools(classifier):
    extraction = classifier.extractor.extract('give the hob a once-over with the sponge')
    assert extraction.verb == 'do' and extraction.objects == (('sponge',), ('hob',))
    assert extraction.instruments == 1
    result = classifier.classify('give the hob a once-over with the sponge')
    assert result.prediction.label == 'wipe'
    assert classifier.extractor.extract('give the sauce a stir').verb == 'stir'
    assert classifier.extractor.extract('give me a knife').objects == ()


def test_give_x_an_unlisted_turn_works_on_x_with_its_tools(classifier):
    extraction = classifier.extractor.extract('give the pot a whirl with the spoon')
    assert extraction.verb == 'whirl' and extraction.objects == (('spoon',), ('pot',))
    result = classifier.classify('give the pot a whirl with the spoon')
    assert result.prediction.label == 'stir' and result.cue == 'spoon'


def test_after_a_verb_that_moves_things_only_its_tool_counts(classifier):
    assert classifier.cues.handles_things('carry') and not classifier.cues.acts_on_things('carry')
    extraction = classifier.extractor.extract('carry the dough across with the rolling pin')
    assert extraction.instruments == 1 and extraction.objects[0] == ('rolling_pin', 'pin')
    found, cue = classifier.object_similarities('carry', extraction.objects, 1)
    assert cue == 'rolling_pin' and found.max() == pytest.approx(0.9)
    assert classifier.object_similarities('carry', (('dough',),), 0) == (None, None)


PATHS = [('move the cloth across the shelf', 'wipe'), ('pass the pin over the dough', 'roll'),
         ('bring the spoon over here', None), ('put the knife in the drawer', None)]


@pytest.mark.parametrize('text, label', PATHS, ids=[t for t, _ in PATHS])
def test_a_thing_moved_along_a_path_is_worked_with(classifier, text, label):
    extraction = classifier.extractor.extract(text)
    assert extraction.path is (label is not None)
    result = classifier.classify(text)
    assert result.prediction.label == (label or UNKNOWN)


LISTED_WINS = [('I sweep the floor with the sponge', 'sweep'),
               ('chop the dough', 'cut'), ('stir the batter with the whisk', 'stir')]


@pytest.mark.parametrize('text, label', LISTED_WINS, ids=[t for t, _ in LISTED_WINS])
def test_a_listed_verb_wins_over_tools_and_objects(classifier, text, label):
    result = classifier.classify(text)
    assert result.prediction.label == label and result.cue is None
    assert result.similarities[label] == pytest.approx(1.0)


NEUTRAL = ['pass me the knife', 'where is the spatula', 'I forgot the peeler',
           'the broom is in the corner', 'put the rolling pin away', 'who used my good knife',
           'the pasta machine was broken by the kids', 'I opened the fridge',
           'the mixing bowl is in the cupboard', 'this cutting board is too small',
           'the sweeping brush is in the cupboard', "the broom's behind the door",
           'carry the rolling pin to the table']


@pytest.mark.parametrize('text', NEUTRAL)
def test_a_tool_that_is_only_handled_names_no_activity(classifier, text):
    result = classifier.classify(text)
    assert result.prediction is None or result.prediction.label == UNKNOWN, result


def test_without_cues_such_lines_score_lower_or_not_at_all(vectors, classifier):
    plain = AudioClassifier(vectors, ACTIVITIES)
    text = 'I will julienne the carrots'
    assert plain.classify(text).similarities['cut'] < classifier.classify(text).similarities['cut']
    assert plain.classify("I'm busy with the broom").prediction is None


def test_cues_of_another_class_list_are_refused(vectors, cues):
    with pytest.raises(ValueError, match='WordNet cues'):
        AudioClassifier(vectors, (ActivityClass('sweep', 'sweep'),), cues=cues)


def test_a_generic_verb_without_tool_or_object_says_nothing(classifier):
    result = classifier.classify('it is getting late')
    assert result.verb == 'get' and result.prediction.label == UNKNOWN
    assert set(result.similarities.values()) == {0.0}


def test_a_tool_said_alone_decides_when_the_verb_beside_it_names_nothing(classifier):
    result = classifier.classify('You left the hob greasy. Cloth.')
    assert result.prediction.label == 'wipe' and result.cue == 'cloth'
    assert classifier.classify('I chopped the onions. Cloth.').prediction.label == 'cut'


def test_a_listed_noun_typed_with_one_slip_is_read_as_it(classifier):
    result = classifier.classify('Do the flor, it is filthy.')
    assert result.prediction.label == 'sweep' and result.cue == 'floor'
    assert classifier.classify('Do the flxxr, it is filthy.').cue is None


def test_a_mess_looked_at_is_decided_by_its_nouns_but_a_thing_looked_at_is_not(classifier):
    assert classifier.classify('look at the state of the hob').prediction.label == 'wipe'
    assert classifier.classify('look at the state of the weather').prediction.label == UNKNOWN
    assert classifier.classify('look at the knife').prediction.label == UNKNOWN


def test_running_a_tool_uses_it_and_running_a_machine_names_no_activity(classifier):
    assert classifier.classify('going to run the broom round the kitchen').prediction.label == \
        'sweep'
    assert classifier.classify('run the dishwasher tonight').prediction.label == UNKNOWN


@pytest.mark.parametrize('text', ['get the casing off the salami',
                                  'squeeze the peas out of their coats',
                                  'the baked potatoes need their jackets taking off',
                                  'the peaches need their outsides off'])
def test_a_covering_that_comes_off_a_food_names_the_class_listing_coverings(classifier, text):
    assert classifier.covering_similarities(classifier.extractor.extract(text)) is not None
    assert classifier.classify(text).prediction.label == 'peel'


@pytest.mark.parametrize('text', ['pull the hairy bits off the coconut',
                                  'pull the wiry strings off the runner beans'])
def test_a_thing_that_is_no_food_coming_off_a_food_is_a_covering_off(classifier, text):
    assert classifier.covering_similarities(classifier.extractor.extract(text)) is not None


@pytest.mark.parametrize('text', ['take the lid off the jar', 'take the coat off the child',
                                  'take the beans off the heat', 'get the sardines off the tray',
                                  'get the rice off the chicken', 'take your gloves off',
                                  'boots off at the door'])
def test_lids_and_coverings_off_things_not_food_are_no_peeling(classifier, text):
    assert classifier.covering_similarities(classifier.extractor.extract(text)) is None


def test_a_verb_first_of_thought_acts_on_a_food_by_its_acting_sense(classifier):
    assert classifier.cues.acts_on_food('shape') and not classifier.cues.acts_on_food('buy')
    assert classifier.classify('shape the marzipan into a ball').prediction.label == 'roll'
    for text in ('I forgot the dough', 'I love the pastry', 'I bought some dough'):
        assert classifier.classify(text).prediction.label == UNKNOWN, text


def test_the_surface_something_comes_off_counts_before_the_thing(classifier):
    assert classifier.classify('get the rings off the worktop').prediction.label == 'wipe'


@pytest.mark.parametrize('text', ['work the sugar into the yolks',
                                  'fold the almonds through the meringue',
                                  'throw the sprouts and bacon together'])
def test_foods_put_together_name_the_class_of_combining(classifier, text):
    assert classifier.classify(text).prediction.label == 'mix'


@pytest.mark.parametrize('text', ['crack the eggs into the pan', 'tip the peas into the colander',
                                  'buy the eggs and milk together'])
def test_foods_put_into_things_or_not_worked_are_not_combined(classifier, text):
    extraction = classifier.extractor.extract(text)
    verb = extraction.verb
    assert classifier.combining_similarities(extraction, verb) is None


def test_cooking_and_heating_verbs_wordnet_relates_to_no_class_reject(classifier):
    assert classifier.cues.other_work('fry') and classifier.cues.other_work('sear')
    assert not classifier.cues.other_work('stir') and not classifier.cues.other_work('julienne')
    for text in ("I'm grilling the sausages", 'sear the steak in the pan', 'reheat the soup'):
        assert classifier.classify(text).prediction.label == UNKNOWN, text


def test_a_thing_kept_moving_and_a_thing_made_thin_are_worked_on(classifier):
    assert classifier.extractor.extract('keep the custard moving').kept_going
    assert classifier.classify('keep the custard moving').prediction.label == 'stir'
    assert classifier.classify('make the tortilla nice and thin').prediction.label == 'roll'


def test_see_to_deals_with_its_object_and_see_alone_does_not(classifier):
    assert classifier.classify('could you see to the crumbs on the stairs').prediction.label == (
        'sweep')
    result = classifier.classify('I can see the crumbs on the stairs')
    assert result.prediction is None or result.prediction.label == UNKNOWN


def test_a_passive_clause_beside_the_verb_keeps_its_tools(classifier):
    text = 'the hob is covered in grease, can you see to it with a sponge'
    assert classifier.classify(text).prediction.label == 'wipe'
    assert classifier.classify('the sponge was used by the kids').cue is None


def test_a_rare_past_form_finds_its_wordnet_verb(classifier):
    assert classifier.wordnet_lemma('butterflie') == 'butterfly'
    assert classifier.wordnet_lemma('julienne') == 'julienne'


@pytest.mark.parametrize('text', ['swirl the warm milk', 'keep the rice moving',
                                  'move the beans about in the pan',
                                  'I kept the jam circling for ten minutes'])
def test_a_food_turned_round_names_the_class_of_cookware_tools(classifier, text):
    assert classifier.cues.rotary >= {'swirl', 'twirl', 'circle'}
    assert {'pan', 'wok', 'saucepan'} <= classifier.cues.cookware
    extraction = classifier.extractor.extract(text)
    assert classifier.rotating_similarities(extraction, extraction.verb) is not None, text
    assert classifier.classify(text).prediction.label == 'stir', text


@pytest.mark.parametrize('text', ['get the pizza dough nice and thin',
                                  'the shortcrust needs to be thinner', 'level the marzipan',
                                  'thin the pastry out a little'])
def test_a_listed_dough_made_thin_flat_or_even_names_the_class_of_flatten(classifier, text):
    assert {'thin', 'flat', 'level', 'even'} <= classifier.cues.flat_shapes
    assert 'thick' not in classifier.cues.flat_shapes  # also a consistency: "thick cream"
    extraction = classifier.extractor.extract(text)
    assert classifier.flattening_similarities(extraction, extraction.verb) is not None, text
    assert classifier.classify(text).prediction.label == 'roll', text


@pytest.mark.parametrize('text', ['the gravy is too thin', 'a thin crust pizza for me',
                                  'the ice on the pond is thin', 'make the onions thin'])
def test_thin_things_that_are_no_listed_dough_name_no_flattening(classifier, text):
    extraction = classifier.extractor.extract(text)
    assert classifier.flattening_similarities(extraction, extraction.verb) is None, text


def test_a_listed_verb_with_a_flat_shape_stays_the_listed_verb(classifier):
    assert classifier.classify('slice the bread thin').prediction.label == 'cut'


@pytest.mark.parametrize('text', ['move the chairs about', 'swirl the curtains',
                                  'I kept the car moving', 'I moved the pan around on the hob'])
def test_things_that_are_no_food_turned_round_are_no_stirring(classifier, text):
    extraction = classifier.extractor.extract(text)
    assert classifier.rotating_similarities(extraction, extraction.verb) is None, text
