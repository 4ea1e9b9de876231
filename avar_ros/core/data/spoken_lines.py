"""Synthetic spoken lines: sentences naming a kitchen activity in many forms, and neutral ones.

The thesis built its audio set from synonyms and verb forms of each class verb ("I'm going to sweep
the floor", "let me give the sauce a stir"). The verbs and synonyms come from the activities file;
the sentence templates and objects live here. Templates are split into two disjoint halves,
'train' and 'test', so that a held-out set never shares a sentence frame with what a model was
tuned on.

A second kind of line names the activity by words no class list holds (`unlisted_set`): a verb
that is a manner or near-synonym of it ("julienne the carrots"), or only the tool or the thing
worked on ("let me use the rolling pin on the dough"). Its words and templates come in two
disjoint banks, 'tune' and 'report': rules are tuned on one and measured on the other.
"""
import re
import zlib
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import ActivityClass

SPLITS = ('any', 'train', 'test')

# Irregular past tense and past participle of the verbs a kitchen class list is likely to hold.
_IRREGULAR = {
    'sweep': ('swept', 'swept'), 'cut': ('cut', 'cut'), 'beat': ('beat', 'beaten'),
    'grind': ('ground', 'ground'), 'grate': ('grated', 'grated'), 'shake': ('shook', 'shaken'),
    'spread': ('spread', 'spread'), 'split': ('split', 'split'), 'wring': ('wrung', 'wrung'),
}

# Objects a line may name per activity label; labels not listed get the generic ones.
_OBJECTS: Dict[str, Tuple[str, ...]] = {
    'sweep': ('the floor', 'the kitchen floor', 'the crumbs', 'the tiles', 'under the table',
              'the dust', 'the corner'),
    'wipe': ('the table', 'the counter', 'the worktop', 'the surface', 'the spill',
             'the table top', 'the board'),
    'cut': ('the onions', 'the carrots', 'the bread', 'the vegetables', 'the tomato',
            'the cucumber', 'the meat', 'the peppers'),
    'stir': ('the sauce', 'the soup', 'the pot', 'the porridge', 'the tea', 'the risotto',
             'the stew'),
    'roll': ('the dough', 'the pastry', 'the pizza base', 'the cookie dough', 'the pie crust'),
    'mix': ('the batter', 'the eggs', 'the ingredients', 'the cream', 'the salad dressing',
            'the flour and the butter', 'the bowl'),
    'peel': ('the potatoes', 'the apple', 'the carrots', 'the orange', 'the banana',
             'the garlic', 'the cucumber'),
}
_GENERIC_OBJECTS = ('it', 'this', 'that', 'the rest', 'everything here')

# Sentence frames. Fields: {base} {third} {ing} {past} {part} {obj} {noun}.
_TEMPLATES = (
    # imperatives and requests
    '{base} {obj}', 'please {base} {obj}', '{base} {obj} now', '{base} {obj} please',
    'could you {base} {obj}', 'can you {base} {obj} for me', 'go and {base} {obj}',
    'someone has to {base} {obj}', 'just {base} {obj}',
    # intentions
    "I'm going to {base} {obj}", 'I am going to {base} {obj}', "I'm gonna {base} {obj}",
    'I want to {base} {obj}', 'I need to {base} {obj}', 'I will {base} {obj}',
    "I'll {base} {obj}", 'I am about to {base} {obj}', "I'm about to {base} {obj}",
    'I start to {base} {obj}', "I'm starting to {base} {obj}", 'let me {base} {obj}',
    "let's {base} {obj}", 'I have to {base} {obj}', 'I should {base} {obj}',
    "I'd like to {base} {obj}", 'time to {base} {obj}', 'now I {base} {obj}',
    'I think I will {base} {obj}', 'I plan to {base} {obj}', 'I must {base} {obj}',
    'I begin to {base} {obj}', "I'll quickly {base} {obj}", 'I try to {base} {obj}',
    'we need to {base} {obj}', 'next I {base} {obj}', 'first I want to {base} {obj}',
    # progressive
    "I'm {ing} {obj}", 'I am {ing} {obj}', 'I am {ing} {obj} right now', "I'm still {ing} {obj}",
    "now I'm {ing} {obj}", "I've been {ing} {obj} for a while", "I'm busy {ing} {obj}",
    'I started {ing} {obj}', 'I keep {ing} {obj}', 'I am currently {ing} {obj}',
    "look, I'm {ing} {obj}", "I'm just {ing} {obj}", 'I began {ing} {obj}',
    'I am in the middle of {ing} {obj}', "we're {ing} {obj}",
    # past and perfect
    'I {past} {obj}', 'I just {past} {obj}', 'I have {part} {obj}', 'I already {past} {obj}',
    "I've {part} {obj}", 'I have just {part} {obj}', 'yesterday I {past} {obj}',
    "I've already {part} {obj}", 'I {past} {obj} a minute ago',
    # third person
    'he {third} {obj}', 'she {third} {obj} every day', 'the chef {third} {obj}',
    'my mother always {third} {obj}',
    # noun and gerund forms
    'time for some {ing}', 'let me give {obj} a {noun}', 'give {obj} a quick {noun}',
    '{obj} needs a {noun}', '{obj} needs {ing}', 'a little {ing} and we are done',
    'now comes the {ing}', 'I love {ing} {obj}', '{ing} {obj} takes a while',
    'I will give {obj} a good {noun}', 'this needs a bit of {ing}', 'the {ing} is next',
    # questions
    'should I {base} {obj}', 'shall I {base} {obj} first', 'do you want me to {base} {obj}',
    'how long should I {base} {obj}', 'is it time to {base} {obj}', 'can I {base} {obj} now',
)

_PREFIXES = ('', '', '', 'okay ', 'so ', 'alright ', 'now ', 'right, ', 'hmm, ', 'well, ',
             'first ', 'next ', 'then ', 'ok robot, ')
_SUFFIXES = ('', '', '', ' now', ' first', ' quickly', ' a bit', ' for a moment', ' again',
             ' carefully', ' then', ' next')

# Lines that name no activity (no class verb, synonym or their forms).
_NEUTRAL_TEMPLATES = (
    'where did I put the {thing}', 'can you hand me the {thing}', 'pass me the {thing} please',
    'have you seen the {thing}', 'the {thing} is over there', 'I need the {thing}',
    'where is the {thing}', 'is there any more {thing}', 'I forgot the {thing}',
    'the {thing} is on the shelf', 'do we still have {thing}', 'bring me the {thing}',
    'hello robot', 'good morning', 'what time is it', 'thank you', 'that looks good',
    'this smells nice', 'I am hungry', 'how are you today', 'the phone is ringing',
    'turn on the light please', 'open the window', 'what is for dinner', 'dinner is almost ready',
    'is the oven hot yet', 'the water is boiling', "I'm waiting for the kettle",
    'remind me to buy milk', 'can you help me', 'what do you think', 'it is getting late',
    'the recipe says two cups', 'put the music on', "I'm tired", 'that was delicious',
    'how many guests are coming', 'the kids will be home soon', 'we are out of {thing}',
    'hmm', 'okay', 'wait a second', 'let me think', 'where was I',
)
_NEUTRAL_THINGS = ('salt', 'pepper', 'spoon', 'towel', 'pan', 'plate', 'lid', 'sugar', 'oil',
                   'knife', 'bowl', 'cup', 'ladle', 'butter', 'milk', 'recipe book', 'oven glove')

_VOWELS = 'aeiou'


def verb_forms(verb: str) -> Dict[str, str]:
    """Return the forms of an English verb: base, third, ing, past, part (participle), noun.

    Regular rules (e-drop, consonant doubling of one-syllable consonant-vowel-consonant verbs,
    y -> ies/ied) plus a small table of irregular verbs. Multi-word verbs inflect the first word.
    """
    head, _, rest = verb.partition(' ')
    tail = f' {rest}' if rest else ''
    if head in _IRREGULAR:
        past, part = _IRREGULAR[head]
    else:
        past = part = _regular_past(head)
    return {'base': verb, 'third': _third(head) + tail, 'ing': _gerund(head) + tail,
            'past': past + tail, 'part': part + tail, 'noun': verb}


def _doubles_final(word: str) -> bool:
    syllables = len(re.findall(f'[{_VOWELS}]+', word))
    return (syllables == 1 and len(word) >= 3 and word[-1] not in _VOWELS + 'wxy'
            and word[-2] in _VOWELS and word[-3] not in _VOWELS)


def _gerund(word: str) -> str:
    if word.endswith('ie'):
        return word[:-2] + 'ying'
    if word.endswith('e') and not word.endswith(('ee', 'ye', 'oe')):
        return word[:-1] + 'ing'
    return word + word[-1] + 'ing' if _doubles_final(word) else word + 'ing'


def _regular_past(word: str) -> str:
    if word.endswith('e'):
        return word + 'd'
    if word.endswith('y') and len(word) > 1 and word[-2] not in _VOWELS:
        return word[:-1] + 'ied'
    return word + word[-1] + 'ed' if _doubles_final(word) else word + 'ed'


def _third(word: str) -> str:
    if word.endswith(('s', 'sh', 'ch', 'x', 'z', 'o')):
        return word + 'es'
    if word.endswith('y') and len(word) > 1 and word[-2] not in _VOWELS:
        return word[:-1] + 'ies'
    return word + 's'


def _in_split(text: str, split: str) -> bool:
    """Assign each template to 'train' or 'test' by a stable hash (about one third is 'test')."""
    if split not in SPLITS:
        raise ValueError(f'split must be one of {list(SPLITS)}, got {split!r}')
    if split == 'any':
        return True
    held_out = zlib.crc32(text.encode()) % 3 == 0
    return held_out == (split == 'test')


def templates(split: str = 'any') -> Tuple[str, ...]:
    """Return the activity sentence templates of `split` ('any', 'train' or 'test')."""
    return tuple(t for t in _TEMPLATES if _in_split(t, split))


def neutral_templates(split: str = 'any') -> Tuple[str, ...]:
    """Return the neutral (no activity) sentence templates of `split`."""
    return tuple(t for t in _NEUTRAL_TEMPLATES if _in_split(t, split))


def _pick(rng: np.random.Generator, options: Sequence[str]) -> str:
    return options[int(rng.integers(len(options)))]


def _decorate(rng: np.random.Generator, template: str, options=_PREFIXES) -> str:
    """Pick a prefix (or suffix) that does not repeat a word of the template."""
    choice = _pick(rng, options)
    if options is _SUFFIXES and not template.endswith('{obj}'):
        return ''
    return '' if choice.strip(' ,') in template.split() else choice


def _finish(text: str) -> str:
    return re.sub(r'\s+', ' ', text).strip()


def spoken_line(activity: ActivityClass, rng: np.random.Generator, split: str = 'any') -> str:
    """Return a synthetic line that names `activity` by its verb or one of its synonyms.

    Args:
        activity: the class; its verb and synonyms are the words used.
        rng: source of randomness (the line is a function of the generator state).
        split: which half of the templates to draw from ('any', 'train', 'test').
    """
    verb = _pick(rng, (activity.verb, activity.verb) + tuple(activity.synonyms))
    forms = verb_forms(verb)
    template = _pick(rng, templates(split))
    obj = _pick(rng, _OBJECTS.get(activity.label, ()) + _GENERIC_OBJECTS)
    text = template.format(obj=obj, **forms)
    return _finish(_decorate(rng, template) + text + _decorate(rng, template, _SUFFIXES))


def neutral_line(rng: np.random.Generator, split: str = 'any') -> str:
    """Return a synthetic line that names no activity ("where did I put the salt")."""
    text = _pick(rng, neutral_templates(split)).format(thing=_pick(rng, _NEUTRAL_THINGS))
    return _finish(_pick(rng, _PREFIXES[:8]) + text)


def utterance_set(activities: Sequence[ActivityClass], seed: int, per_class: int = 50,
                  neutral_fraction: float = 0.15,
                  split: str = 'test') -> List[Tuple[str, Optional[str]]]:
    """Return a shuffled evaluation set of (text, label) pairs; label None for neutral lines.

    Args:
        activities: the classes to name (labels, verbs, synonyms from the activities file).
        seed: seed of the generator; the same seed gives the same set.
        per_class: number of lines naming each activity.
        neutral_fraction: share of neutral lines in the returned set, in [0, 1).
        split: template half to draw from; the default 'test' is disjoint from 'train'.
    """
    if not 0.0 <= neutral_fraction < 1.0:
        raise ValueError(f'neutral_fraction must lie in [0, 1), got {neutral_fraction}')
    rng = np.random.default_rng(seed)
    items: List[Tuple[str, Optional[str]]] = []
    for activity in activities:
        items += _distinct(lambda: spoken_line(activity, rng, split), per_class, activity.label)
    n_neutral = int(round(len(items) * neutral_fraction / (1.0 - neutral_fraction)))
    items += _distinct(lambda: neutral_line(rng, split), n_neutral, None)
    order = rng.permutation(len(items))
    return [items[i] for i in order]


def _distinct(draw, count: int, label: Optional[str]) -> List[Tuple[str, Optional[str]]]:
    """Draw `count` lines, avoiding repeats while the generator still finds new ones."""
    seen, out = set(), []
    for _ in range(count):
        text = draw()
        for _ in range(20):
            if text not in seen:
                break
            text = draw()
        seen.add(text)
        out.append((text, label))
    return out


# Words no class list holds, per activity label and bank: verbs (manners, near-synonyms), tools
# and objects. The banks share no word; labels not listed get no such lines.
_UNLISTED: Dict[str, Dict[str, Dict[str, Tuple[str, ...]]]] = {
    'sweep': {'tune': {'verbs': (), 'tools': ('broom',), 'objects': ('the crumbs',)},
              'report': {'verbs': (), 'tools': ('dustpan', 'besom'),
                         'objects': ('the dirt on the floor',)}},
    'wipe': {'tune': {'verbs': ('sponge', 'mop', 'scour', 'wash'), 'tools': ('sponge', 'cloth'),
                      'objects': ('the spill',)},
             'report': {'verbs': ('swab', 'towel', 'dust', 'rub'), 'tools': ('rag', 'dishcloth'),
                        'objects': ('the stains',)}},
    'cut': {'tune': {'verbs': ('mince', 'carve', 'hack', 'cube'),
                     'tools': ('knife', 'chopping board'), 'objects': ()},
            'report': {'verbs': ('julienne', 'trim', 'halve', 'shred'),
                       'tools': ('cleaver', 'cutting board'), 'objects': ()}},
    'stir': {'tune': {'verbs': ('swirl', 'churn'), 'tools': ('wooden spoon', 'ladle'),
                      'objects': ()},
             'report': {'verbs': ('agitate',), 'tools': ('spoon', 'stirrer'), 'objects': ()}},
    'roll': {'tune': {'verbs': ('press out', 'spread out'), 'tools': ('rolling pin',),
                      'objects': ('the dough',)},
             'report': {'verbs': ('stretch out', 'thin out'), 'tools': ('pin',),
                        'objects': ('the pastry', 'the pie crust')}},
    'mix': {'tune': {'verbs': ('combine', 'whip', 'cream'), 'tools': ('mixer',),
                     'objects': ('the batter',)},
            'report': {'verbs': ('fold', 'toss', 'scramble', 'incorporate'),
                       'tools': ('blender', 'mixing bowl'), 'objects': ()}},
    'peel': {'tune': {'verbs': ('pare', 'strip', 'shell'), 'tools': ('peeler',),
                      'objects': ('the skins',)},
             'report': {'verbs': ('husk', 'zest', 'scrape', 'hull'),
                        'tools': ('paring knife', 'vegetable peeler'), 'objects': ('the rind',)}},
}
BANKS = ('tune', 'report')
_UNLISTED_TEMPLATES = {
    'verbs': {'tune': ("I'm going to {base} {obj}", '{base} {obj} please', 'I am {ing} {obj}',
                       'let me {base} {obj}', 'now I {base} {obj}'),
              'report': ("I'll {base} {obj} now", 'time to {base} {obj}', 'I {past} {obj}',
                         'could you {base} {obj}', "I'm just {ing} {obj}")},
    'tools': {'tune': ('let me use the {tool} on {obj}', "I'm working with the {tool}",
                       'now the {tool}', "I'll do {obj} with the {tool}"),
              'report': ('using the {tool} on {obj} now', "I'm busy with the {tool}",
                         'okay, {obj} with the {tool}', 'time for the {tool}')},
    'objects': {'tune': ("I'm working on {thing}", 'I will deal with {thing} now'),
                'report': ('now {thing}', 'let me handle {thing}')},
}


def unlisted_line(label: str, rng: np.random.Generator, bank: str = 'report') -> str:
    """Return a synthetic line naming activity `label` by an unlisted verb, a tool or an object.

    Raises:
        ValueError: unknown bank, or no unlisted words for `label`.
    """
    if bank not in BANKS:
        raise ValueError(f'bank must be one of {list(BANKS)}, got {bank!r}')
    words = _UNLISTED.get(label, {}).get(bank)
    if not words:
        raise ValueError(f'no unlisted words for activity {label!r}')
    kind = _pick(rng, [k for k in ('verbs', 'tools', 'objects') if words[k]])
    template = _pick(rng, _UNLISTED_TEMPLATES[kind][bank])
    obj = _pick(rng, _OBJECTS.get(label, ()) + _GENERIC_OBJECTS)
    if kind == 'verbs':
        text = template.format(obj=obj, **verb_forms(_pick(rng, words['verbs'])))
    elif kind == 'tools':
        text = template.format(obj=obj, tool=_pick(rng, words['tools']))
    else:
        text = template.format(thing=_pick(rng, words['objects']))
    return _finish(text)


def unlisted_set(activities: Sequence[ActivityClass], seed: int, per_class: int = 30,
                 bank: str = 'report') -> List[Tuple[str, Optional[str]]]:
    """Return shuffled (text, label) lines naming activities by unlisted words (`unlisted_line`).

    Activities without unlisted words in this generator are left out.
    """
    rng = np.random.default_rng(seed)
    items: List[Tuple[str, Optional[str]]] = []
    for activity in activities:
        if activity.label in _UNLISTED:
            items += _distinct(lambda: unlisted_line(activity.label, rng, bank), per_class,
                               activity.label)
    order = rng.permutation(len(items))
    return [items[i] for i in order]
