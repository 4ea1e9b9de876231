"""Content-verb extraction on a table of sentences, with and without light-verb resolution."""
import pytest

from avar_ros.core.audio.verbs import VerbExtractor

# (sentence, content verb with resolution, parse-root verb without it)
TABLE = [
    ('I am going to sweep the kitchen', 'sweep', 'go'),
    ("I'm gonna sweep", 'sweep', 'go'),
    ('I want to cut the onions', 'cut', 'want'),
    ('I need to wipe the table', 'wipe', 'need'),
    ('Let me peel the potatoes', 'peel', 'let'),
    ("Let's stir it", 'stir', 'let'),
    ('I start to mix the batter', 'mix', 'start'),
    ('I begin mixing the flour', 'mix', 'begin'),
    ("I'm trying to chop the carrots", 'chop', 'try'),
    ('I have to whisk the eggs', 'whisk', 'have'),
    ("I'd like to peel an apple", 'peel', 'like'),
    ('I keep stirring', 'stir', 'keep'),
    ('The floor needs sweeping', 'sweep', 'need'),
    ("I'm going to go and sweep", 'sweep', 'go'),
    ('Could you help me cut the onions', 'cut', 'help'),
    ('let me give the sauce a stir', 'stir', 'let'),
    ('give the floor a quick sweep', 'sweep', 'give'),
    ('the pot needs a stir', 'stir', 'need'),
    ('now comes the peeling', 'peel', 'come'),
    ('I did the cutting', 'cut', 'do'),
    ('this needs a bit of mixing', 'mix', 'need'),
    ('cutting the bread takes a while', 'cut', 'take'),
    ('I need the salt', 'need', 'need'),
    ('I am about to roll the dough', 'roll', 'roll'),
    ('I will stir the soup', 'stir', 'stir'),
    ('Sweep the floor', 'sweep', 'sweep'),
    ('Brush the floor', 'brush', 'brush'),
    ('peel', 'peel', 'peel'),
    ('okay dice the onions please', 'dice', 'dice'),
    ('I think I will sweep the tiles now', 'sweep', 'think'),
    ('I am sweeping', 'sweep', 'sweep'),
    ("I'll be rolling out the dough", 'roll', 'roll'),
    ('Time for some sweeping', 'sweep', 'sweep'),
    ('I cut the bread and then I wipe the table', 'cut', 'cut'),
    ("I'm done with cutting, now I mix", 'mix', 'mix'),
    ('Okay, now the dough. Roll it out.', 'roll', 'roll'),
]

NO_EVIDENCE = [
    ('Hello there', 'no_verb'),
    ('What a nice day', 'no_verb'),
    ('the kitchen is dirty', 'no_verb'),
    ('The onions', 'no_verb'),
    ('\U0001F600\U0001F600', 'no_words'),
    ('Ich schneide die Zwiebeln', 'not_english'),
    ('Je vais couper les oignons', 'not_english'),
]


@pytest.fixture(scope='module')
def resolving():
    return VerbExtractor(resolve_light_verbs=True)


@pytest.fixture(scope='module')
def root_only(resolving):
    return VerbExtractor(resolve_light_verbs=False, nlp=resolving.nlp)


@pytest.mark.parametrize('sentence,verb,_', TABLE, ids=[t[0] for t in TABLE])
def test_light_verbs_resolve_to_the_content_verb(resolving, sentence, verb, _):
    assert resolving.extract(sentence).verb == verb


@pytest.mark.parametrize('sentence,_,root', TABLE, ids=[t[0] for t in TABLE])
def test_without_resolution_the_parse_root_is_taken(root_only, sentence, _, root):
    assert root_only.extract(sentence).verb == root


@pytest.mark.parametrize('sentence,reason', NO_EVIDENCE, ids=[t[0] for t in NO_EVIDENCE])
def test_no_verb_is_no_evidence_not_a_guess(resolving, sentence, reason):
    extraction = resolving.extract(sentence)
    assert extraction.verb is None
    assert extraction.reason == reason


def test_every_sentence_contributes_a_candidate_and_the_first_wins(resolving):
    extraction = resolving.extract('Hello. I want to peel the apple. Then I will cut it.')
    assert extraction.candidates == ('peel', 'cut')
    assert extraction.verb == 'peel'


@pytest.mark.parametrize('form,lemma', [('sweeping', 'sweep'), ('wiping', 'wipe'),
                                        ('cutting', 'cut'), ('stirring', 'stir')])
def test_ing_forms_lemmatise_to_the_verb(resolving, form, lemma):
    assert resolving.verb_lemma(form) == lemma


def test_the_string_store_stays_bounded_over_many_new_words(resolving):
    strings = resolving.nlp.vocab.strings
    resolving.extract('please florbize the zqxwug now')
    before = len(strings)
    for i in range(3000):
        resolving.extract(f'please florb{i}ize the zqx{i}wug with the {i}gloop')
    assert len(strings) == before  # without the memory zone: about 3 new strings per line
    assert resolving.extract('I am going to sweep the kitchen').verb == 'sweep'


def test_components_the_extractor_does_not_use_are_not_loaded(resolving):
    assert resolving.nlp.component_names == ['tok2vec', 'tagger', 'parser', 'attribute_ruler',
                                             'lemmatizer']


OBJECTS = [
    ('now the crumbs on the floor', None, (('crumb',), ('floor',))),
    ("I'm busy with the peeler", None, (('peeler',),)),
    ('mop the floor with the sponge', 'mop', (('sponge',), ('floor',))),
    ('the dough is in the fridge', None, ()),
    ('zest the orange', 'zest', (('orange',),)),  # spaCy: a superlative adjective root
    ('the cleaver on the ribs please', None, (('cleaver',), ('rib',))),  # "please" is the root
    ('pass the salt please', 'pass', (('salt',),)),
    ('the hob needs doing', 'do', (('hob',),)),  # X of "X needs doing" is worked on
    ("where's the cleaver, the ribs need doing", 'do', (('cleaver',), ('rib',))),
    ('the grater, the cheese needs doing', 'do', (('grater',), ('cheese',))),
    ('a cloth for the table, it is filthy', None, (('cloth',), ('table',))),  # before the root
    ('my keys, where are they', None, ()),  # asks: no tool or object
    ('Dustpan, under the table, quick.', None, (('dustpan',),)),  # an adjective root
    ('Big bowl, wooden spoon: the batter.', None, (('bowl',), ('spoon',), ('batter',))),
    ('turn the radio down a bit', 'turn', (('radio',),)),  # how much, not what
    ('simmer the stock two minutes', 'simmer', (('stock',),)),
]


@pytest.mark.parametrize('text, verb, objects', OBJECTS, ids=[t for t, _, _ in OBJECTS])
def test_tool_and_object_nouns_come_with_the_verb(text, verb, objects):
    found = VerbExtractor().extract(text)
    assert found.verb == verb and found.objects == objects


def test_words_that_may_be_verbs_anywhere_are_mentioned(resolving):
    mentions = resolving.extract('Alright, type a gun, dice, and miss in.').mentions
    assert [form for form, _ in mentions] == ['type', 'dice', 'miss']
    assert resolving.extract('the sweeping brush is in the cupboard').mentions == ()
    assert resolving.extract('is the food processor clean').mentions == ()


@pytest.mark.parametrize('text, verb', [
    ('while the pasta boils, could you do the carrots', 'do'),
    ('I took the skin off the onions before frying them', 'take'),
    ('can you do the bread I baked', 'do'),
    ('while the pasta boils, chop the carrots', 'chop')])
def test_a_verb_of_a_framing_clause_is_not_the_content_verb_beside_a_light_one(
        resolving, text, verb):
    assert resolving.extract(text).verb == verb


@pytest.mark.parametrize('text, verb', [
    ('would you mind julienning the carrots for me', 'julienne'),
    ('I was wondering if you could mop up the spill', 'mop'),
    ('do you mind scrubbing the hob', 'scrub')])
def test_polite_request_frames_resolve_to_the_requested_verb(resolving, text, verb):
    assert resolving.extract(text).verb == verb


@pytest.mark.parametrize('text, verb, objects', [
    ('could you see to the hallway, it is full of sand', 'see', (('hallway',), ('sand',))),
    ('Do the counter for me, it is covered in jam', 'do', (('counter',), ('jam',))),
    ('chop the leeks for me, will you', 'chop', (('leek',),)),
    ('Move the spoon round the soup now and then, will you.', 'move',
     (('spoon',), ('soup',)))])
def test_a_request_spliced_before_a_clause_that_only_describes_is_the_content(
        resolving, text, verb, objects):
    found = resolving.extract(text)  # spaCy makes "it is covered" or "will you" the root
    assert (found.verb, found.objects) == (verb, objects)


@pytest.mark.parametrize('text, verb', [
    ('is it okay if you scrub the hob', 'scrub'),
    ('is it possible for you to scrub the hob', 'scrub'),
    ('is there a way for you to dice these', 'dice'),
    ('is it too much to ask for you to mop the floor', 'mop'),
    ('Is the butter softened enough for you to work it into the sugar?', 'work'),  # passive
    ('if you are heading out, take the bins', 'take')])  # a condition, not a request
def test_a_clause_asked_for_by_be_ask_or_a_passive_is_the_requested_verb(resolving, text, verb):
    assert resolving.extract(text).verb == verb


def test_a_spliced_description_does_not_make_the_request_passive(resolving):
    assert resolving.extract('Do the counter for me, it is covered in jam').objects
    assert resolving.extract('the pasta machine is broken').objects == ()


def test_what_a_go_is_given_to_counts_where_spacy_tags_it_a_verb(resolving):
    found = resolving.extract('give the tomato sauce a quick go with the ladle')
    assert found.objects == (('ladle',), ('tomato_sauce', 'sauce'))  # spaCy: "sauce" a verb


def test_a_quick_going_over_is_doing_the_thing_with_the_tool(resolving):
    found = resolving.extract('give the worktop a quick going over with the sponge')
    assert (found.verb, found.objects, found.instruments) == (
        'do', (('sponge',), ('worktop',)), 1)


def test_keeping_a_food_moving_and_moving_a_tool_round_are_seen(resolving):
    assert resolving.extract('keep the sauce moving in the pan').kept_going
    assert not resolving.extract('the sauce in the pan is moving').kept_going
    found = resolving.extract('would you move the spoon round the saucepan constantly')
    assert found.path and found.goes_round
    assert not resolving.extract('put the knife in the drawer').path


@pytest.mark.parametrize('text, verb', [
    ('I spent an hour scrubbing the hob', 'scrub'),
    ('it took me ages to dice the onions', 'dice'),
    ('I need the knife to cut the bread', 'cut')])
def test_time_spent_and_things_needed_resolve_to_what_they_are_for(resolving, text, verb):
    assert resolving.extract(text).verb == verb


def test_that_is_the_thing_done_does_it(resolving):
    found = resolving.extract("that's the hallway done")
    assert (found.verb, found.objects) == ('do', (('hallway',),))


def test_the_nouns_of_sentences_without_a_verb_are_kept_apart(resolving):
    found = resolving.extract('You left the hob greasy. Cloth.')
    assert found.verb == 'leave' and found.loose == (('cloth',),)
    assert resolving.extract('You left the hob greasy.').loose == ()


def test_adjectives_that_modify_no_noun_are_shapes_with_the_nouns_of_their_sentence(resolving):
    found = resolving.extract('make the pastry thinner')
    assert found.shapes == ('thin',) and ('pastry',) in found.shaped
    assert resolving.extract('the pastry needs to be a lot thinner').shapes == ('thin',)
    found = resolving.extract('cut thin slices of the ham')
    assert (found.shapes, found.shaped) == ((), ())


def test_a_food_with_round_after_it_goes_round_where_spacy_makes_one_noun(resolving):
    found = resolving.extract('swirl the tea round')  # spaCy: the noun "tea round"
    assert found.objects == (('tea',),) and found.goes_round
