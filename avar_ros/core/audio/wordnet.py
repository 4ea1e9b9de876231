"""WordNet cues for verbs and nouns no class lists: manners of an activity, its tools and objects.

WordNet 3.0 (Debian `wordnet-base`) knows that julienne and mince are manners of cutting, that
sponge and towel are manners of wiping, that a broom is "a cleaning implement for sweeping" and
that dough is "stiff enough to knead or roll". From the class words of the activities (verb and
synonyms) this module builds one small table per class list:

- `verbs`: verb lemma -> score per class. A verb scores with a class when one of its first
  `VERB_SENSES` senses that is no feeling, thought, perception, possession, communication or
  social act (`NOT_ACTING_LEXNAMES`: not "mince: make less severe", "heat: arouse feelings" ->
  stir up), or a hypernym of it up to `VERB_DEPTH` steps up (a troponym is a manner
  of its hypernym), holds a class word (or one with a particle: wipe_up): score
  `VERB_BASE * SENSE_DECAY**rank * DEPTH_DECAY**depth`; or when the sense's gloss holds one
  ("mop: to wash or wipe with a mop") or a noun derived from one ("fold: incorporate ... into
  a mixture"), scored as in a noun's gloss. Words after a negation (`_NEGATION`: "... without
  stirring or beating") count in no gloss.
- `nouns`: noun lemma (compounds joined by '_') -> score per class, from its first `NOUN_SENSES`
  senses and their direct hypernyms: a verb sense derived from it that is its use (its gloss
  names the noun, or the noun is its agent: peeler -> peel, broom -> the verb broom, a manner of
  sweeping; not floor -> "knock down"), a class word in a compound ("rolling_pin"), or a class word
  in the gloss, stronger in a purpose clause ("for sweeping", "used to roll").
- association (`association_tables`), for the nouns and verbs left without a score: how much more
  often than chance a form of the word shares a dictionary paragraph (GCIDE entries, WordNet
  synsets with their glosses: the fastText corpus) with a form of each class word ("ladle out
  soup", "crumbs swept from the table"). Per class the Ochiai coefficient co / sqrt(n_word *
  n_class), shared out over the classes, weighed by how far the co-occurrence lies above chance
  (lift, log-scaled: 1 at `ASSOC_LIFT`, 0 at chance) and damped when there are few: score
  `ASSOC_BASE * share * min(1, log(lift) / log(ASSOC_LIFT)) * (1 - exp(-co_total / ASSOC_COUNT))`.
  A word without any takes, times `ASSOC_GLOSS`, the best association of a noun in the gloss of
  its first `NOUN_SENSES` senses ("ladle: a spoon-shaped vessel ..." -> spoon -> stir). Stop
  words take no part: as nouns ("a": vitamin A, "be": beryllium) they joined every gloss. A
  verb most of whose tagged uses (SemCor counts, `CONFIDENT_SHARE`) are its first sense takes
  none: "roast", "bake", "toast" are what WordNet says, not cutting or rolling. Nor does a food
  (a noun with a sense in `FOOD_LEXNAMES`): a lemon, a prawn is cut, peeled, squeezed or thawed.
  Nor does a noun whose first sense is no physical thing (`PHYSICAL_LEXNAMES`: music, a tap of
  a finger, a toaster who proposes a toast), nor what people wear, sit at or keep things in, or
  a machine that does its own job (`NOT_WORKED_ON`: gloves, chairs, fridges).
- listed nouns: the `tools` and `objects` of an activity (config/activities.yaml) score
  `LISTED_TOOL` / `LISTED_OBJECT` with it, and so do the nouns whose first `NOUN_SENSES` senses
  are kinds of a listed noun's first sense, up to `LISTED_DEPTH` hypernym steps (decayed by
  `LISTED_DECAY` per step: a cleaver is a knife, minestrone a soup). Such a noun's row is this
  score alone: the user's list outranks the dictionary's guesses.
- verbs whose gloss removes or uses a listed noun ("shell: remove from the shell", "degrease:
  remove grease from", "knife: use a knife on") score `GLOSS` with its activity
  (`listed_gloss_scores`).
- `wordnet_verbs`: every WordNet verb lemma; for them the classifier trusts WordNet over the
  word vectors (no relation in WordNet: no relation).
- `activity_verbs`: verbs one of whose first `ACTING_SENSES` senses acts on or moves a thing
  (lexicographer files verb.contact, verb.change, verb.creation, verb.motion: "push the broom",
  "shell": remove the husks), unless the first sense places, carries or travels (below `PLACING`:
  put, set, lay, bring, carry, pass, walk, move) or is no action (verb.emotion, cognition,
  perception, possession, communication, social: "love", "forget", "buy", "want"; only where
  most of its tagged uses are that sense, `CONFIDENT_SHARE`: "sop up the juice" acts); a stative
  first sense does not count: "stretch: occupy a large area", "stretch the pasta sheet");
  only with such a verb (or none) does a tool or object decide the activity ("buy a knife",
  "love this whisk" do not; "pass me the knife" neither: its recipient says so).
  `handling_verbs`: those left out only by `PLACING`; after them only a tool ("with the ladle")
  decides. `acting_sense_verbs`: the others with such a sense among their first
  `ACTING_SENSES` ("shape": influence, make, give form to); with a food as object they act on
  it ("shape the dough into a sausage").
- `other_work_verbs`: verbs one of whose first `OTHER_WORK_SENSES` senses cooks or heats (below
  `OTHER_WORK`: fry, toast, roast, sear, reheat) and whose senses relate them to no class: other
  kitchen work, so the classifier gives them no class, by their association or their nouns.
- `coverings`: nouns whose first `NOUN_SENSES` senses hold a kind of covering (`COVERINGS`:
  skin, husk, pod, jacket, casing, wrapper, outside; not a lid or cap, nor clothing or footwear,
  `NOT_COVERINGS`);
  `foods`: nouns with a sense in `FOOD_LEXNAMES`. A covering taken off a food names the class
  most of whose listed objects are coverings (classifier.py).
- `rotary_verbs`: verbs one of whose first `ACTING_SENSES` senses turns or moves in circles
  (below `ROTARY`: swirl, twirl, whirl, spin, circle, gyrate); `cookware`: nouns whose first
  `NOUN_SENSES` senses hold a kind of cooking utensil (`COOKWARE`: pan, pot, wok, saucepan). A
  food turned round names the class most of whose listed tools are cookware (classifier.py).
- `flat_shapes`: the words of the senses in `FLAT_SHAPES` (thin, flat, level, plane, even): a
  listed object brought to such a shape ("get the pastry thin", "level the puff pastry") names
  the class that lists or relates "flatten" (classifier.py).

nltk's WordNet reader reads the Debian files offline once two gaps are filled: a `lexnames` file
and `map_wn()` returning None (nltk otherwise maps from a downloaded corpus); nltk also refuses
files that are links or lie outside its data path, so the files are copied into the cache. nltk
imports scipy and torch-aware code, so the table is built in a child process
(`python -m avar_ros.core.audio.wordnet`) and cached as .npz (words and a float32 matrix per
kind), keyed by this file's source and the class words (tables of an older source are removed):
the node only reads that file.
"""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Dict, Iterable, Optional, Sequence

import numpy as np

WORDNET_DIR = Path('/usr/share/wordnet')
VERB_SENSES, VERB_DEPTH, VERB_BASE, SENSE_DECAY, DEPTH_DECAY = 4, 2, 0.9, 0.93, 0.9
NOUN_SENSES = 2
# Association (chosen on the tune lines): scale, co-occurrences for full weight, the lift over
# chance that counts fully (log-scaled, lift 1 = 0), scores below KEEP dropped.
ASSOC_BASE, ASSOC_COUNT, ASSOC_LIFT, ASSOC_KEEP, ASSOC_GLOSS = 1.0, 2.0, 5.0, 0.05, 0.8
DERIVED, COMPOUND, PURPOSE, GLOSS, HYPERNYM_DECAY = 0.85, 0.85, 0.8, 0.7, 0.85
LISTED_TOOL, LISTED_OBJECT, LISTED_DEPTH, LISTED_DECAY = 0.9, 0.8, 2, 0.85
ACTIVITY_LEXNAMES = ('verb.contact', 'verb.change', 'verb.creation', 'verb.motion')
NOT_ACTING_LEXNAMES = ('verb.emotion', 'verb.cognition', 'verb.perception', 'verb.possession',
                       'verb.communication', 'verb.social')
ACTING_SENSES = 3
# A verb's first sense is a confident one when it holds this share of the verb's tagged uses
# (SemCor counts, cntlist.rev) and at least this many: such a verb takes no association score.
CONFIDENT_SHARE, CONFIDENT_COUNT = 0.5, 3
# First senses below these place, carry or travel, and do not work on the thing: put, set, lay;
# bring, carry, fetch; pass, walk, move (travel.v.01); leave.
PLACING = ('put.v.01', 'transport.v.02', 'bring.v.04', 'travel.v.01', 'leave.v.01')
_PURPOSE_WORDS = ('for', 'to', 'in')  # "for sweeping", "used to roll", "used in paring"
_NEGATION = ('without', 'not')  # "fold: ... turning it over without stirring": no stirring
_PARTICLES = ('up', 'down', 'out', 'off', 'away', 'over')  # wipe_up, roll_out, peel_off
_REMOVE, _USE = {'remove', 'removing', 'from', 'of', 'off'}, {'with', 'use', 'using'}
LISTED_GLOSS_WINDOW = 3
# Other kitchen work: a verb one of whose first OTHER_WORK_SENSES senses lies below these (cook,
# heat: fry, toast, roast, sear, reheat) and whose senses relate it to no class.
OTHER_WORK, OTHER_WORK_SENSES = ('cook.v.02', 'cook.v.03', 'heat.v.01'), 3
# Coverings (skins, husks, jackets, casings, wrappers, and an outside: "get the fuzzy outside
# off the kiwis"), not the tops that close a container, nor what people wear ("take your gloves
# off", "boots off at the door").
COVERINGS = ('covering.n.01', 'covering.n.02', 'outside.n.02')
NOT_COVERINGS = ('top.n.09', 'clothing.n.01', 'footwear.n.02')
FOOD_LEXNAMES = ('noun.food', 'noun.plant', 'noun.animal')
# A noun takes an association score only when its first sense is a physical thing, and none of
# its first `NOUN_SENSES` senses is a thing that none of the activities works on or with: what
# people wear, sit at or store things in, or a machine that does its own job ("turn the music
# up", "turn on the tap": a sound; "pull up a chair", "grab the gloves", "empty the fridge").
PHYSICAL_LEXNAMES = FOOD_LEXNAMES + ('noun.artifact', 'noun.substance', 'noun.object',
                                     'noun.shape', 'noun.body')
NOT_WORKED_ON = ('clothing.n.01', 'furniture.n.01', 'home_appliance.n.01')
# Turning or moving in circles (swirl, twirl, whirl, spin, circle, gyrate); cookware (pan, pot,
# wok): the class whose listed tools are most often cookware is the one that turns food round.
ROTARY = ('revolve.v.01', 'rotate.v.04', 'circle.v.02', 'eddy.v.01', 'gyrate.v.01')
COOKWARE = ('cooking_utensil.n.01',)
# The shapes flattening brings a dough to: of small extent between its surfaces, without slope,
# without variation. Not thick: it is also a consistency ("the cream needs to be thick").
FLAT_SHAPES = ('thin.a.01', 'flat.s.01', 'even.a.03')
# The 45 lexicographer files of WordNet 3.0 (lexnames(5WN)), in file-number order.
LEXNAMES = (
    'adj.all adj.pert adv.all noun.Tops noun.act noun.animal noun.artifact noun.attribute '
    'noun.body noun.cognition noun.communication noun.event noun.feeling noun.food noun.group '
    'noun.location noun.motive noun.object noun.person noun.phenomenon noun.plant '
    'noun.possession noun.process noun.quantity noun.relation noun.shape noun.state '
    'noun.substance noun.time verb.body verb.change verb.cognition verb.communication '
    'verb.competition verb.consumption verb.contact verb.creation verb.emotion verb.motion '
    'verb.perception verb.possession verb.social verb.stative verb.weather adj.ppl').split()
_SYNTACTIC_CATEGORY = {'adj': 3, 'adv': 4, 'noun': 1, 'verb': 2}
_WORD = re.compile(r"[a-z]+")


def default_cache() -> Path:
    """Return the folder of the WordNet copy and the cue tables ($AVAR_CACHE/wordnet)."""
    return Path(os.environ.get('AVAR_CACHE', Path.home() / '.cache' / 'avar_ros')) / 'wordnet'


def open_wordnet(cache: Path):
    """Return nltk's WordNet reader over a copy of the Debian files in `cache`/dict.

    Raises:
        FileNotFoundError: the Debian package wordnet-base is not installed.
    """
    source = WORDNET_DIR / 'data.verb'
    if not source.is_file():
        raise FileNotFoundError(f'{source} missing: `apt-get install -y wordnet-base`')
    folder = Path(cache) / 'dict'
    folder.mkdir(parents=True, exist_ok=True)
    for name in [f'{kind}.{pos}' for kind in ('data', 'index')
                 for pos in ('noun', 'verb', 'adj', 'adv')] + [
                     f'{pos}.exc' for pos in ('noun', 'verb', 'adj', 'adv')] + ['cntlist.rev']:
        target = folder / name
        if not target.is_file() or target.stat().st_size != (WORDNET_DIR / name).stat().st_size:
            shutil.copyfile(WORDNET_DIR / name, target)
    (folder / 'lexnames').write_text(''.join(
        f'{i:02d}\t{name}\t{_SYNTACTIC_CATEGORY[name.split(".")[0]]}\n'
        for i, name in enumerate(LEXNAMES)))
    import warnings

    import nltk.data
    from nltk.corpus.reader.wordnet import WordNetCorpusReader
    if str(folder) not in nltk.data.path:
        nltk.data.path.append(str(folder))

    class OfflineWordNet(WordNetCorpusReader):
        def map_wn(self, version='oewn'):
            return None
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # "multilingual functions are not available"
        return OfflineWordNet(str(folder), None)


def _class_of(name: str, owner: Dict[str, str]) -> Optional[str]:
    """Return the class of a WordNet lemma name: a class word, or one with a particle (wipe_up)."""
    if name in owner:
        return owner[name]
    head, _, rest = name.partition('_')
    return owner.get(head) if rest in _PARTICLES else None


def synset_scores(synset, owner: Dict[str, str], skip: str = '') -> Dict[str, float]:
    """Return class -> score of a verb sense through its lemmas and hypernyms (depth-decayed)."""
    scores: Dict[str, float] = {}
    frontier, seen = [(synset, 0)], set()
    while frontier:
        current, depth = frontier.pop(0)
        if current in seen:
            continue
        seen.add(current)
        for name in current.lemma_names():
            label = _class_of(name, owner) if name != skip else None
            if label:
                scores[label] = max(scores.get(label, 0.0), DEPTH_DECAY ** depth)
        if depth < VERB_DEPTH:
            frontier += [(h, depth + 1) for h in current.hypernyms() + current.verb_groups()]
    return scores


def verb_scores(wn, verb: str, owner: Dict[str, str], prefixes) -> Dict[str, float]:
    """Return class -> score of `verb` through its senses, hypernyms and glosses."""
    scores: Dict[str, float] = {}
    for rank, sense in enumerate(wn.synsets(verb, 'v')[:VERB_SENSES]):
        if sense.lexname() in NOT_ACTING_LEXNAMES:
            continue
        found = {label: score * VERB_BASE
                 for label, score in synset_scores(sense, owner, verb).items()}
        for label, score in _gloss_scores(wn, sense, owner, prefixes, verb, True).items():
            found[label] = max(found.get(label, 0.0), score)
        for label, score in found.items():
            scores[label] = max(scores.get(label, 0.0), score * SENSE_DECAY ** rank)
    return scores


def _gloss_scores(wn, synset, owner: Dict[str, str], prefixes,
                  skip: str = '', nouns: bool = False) -> Dict[str, float]:
    """Return class -> score of the class words in `synset`'s gloss, up to a negation.

    With `nouns`, a noun derived from a class verb counts as it ("into a mixture": mix).
    """
    words = _WORD.findall(synset.definition().lower())
    words = words[:next((i for i, w in enumerate(words) if w in _NEGATION), len(words))]
    scores: Dict[str, float] = {}
    for i, word in enumerate(words):
        if word[:3] not in prefixes:
            continue
        lemma = word if word in owner else wn.morphy(word, 'v')
        if nouns and lemma not in owner:
            lemma = next((r.name() for sense in wn.synsets(word, 'n')[:1]
                          for base in sense.lemmas() for r in base.derivationally_related_forms()
                          if r.synset().pos() == 'v' and r.name() in owner), lemma)
        if lemma in owner and lemma != skip:
            purpose = i > 0 and words[i - 1] in _PURPOSE_WORDS
            score = PURPOSE if purpose else GLOSS
            scores[owner[lemma]] = max(scores.get(owner[lemma], 0.0), score)
    return scores


def noun_scores(wn, noun: str, owner: Dict[str, str], prefixes) -> Dict[str, float]:
    """Return class -> score of a tool or object noun (module docstring)."""
    scores: Dict[str, float] = {}

    def add(found: Dict[str, float], factor: float) -> None:
        for label, score in found.items():
            scores[label] = max(scores.get(label, 0.0), score * factor)
    for rank, sense in enumerate(wn.synsets(noun, 'n')[:NOUN_SENSES]):
        decay = SENSE_DECAY ** rank
        for lemma in sense.lemmas():
            for related in lemma.derivationally_related_forms():
                if _names_its_noun(related.synset(), noun):  # that verb sense, its hypernyms
                    add(synset_scores(related.synset(), owner), decay * DERIVED)
            for part in lemma.name().split('_')[:-1]:
                part = part if part in owner else wn.morphy(part, 'v')
                if part in owner:
                    add({owner[part]: COMPOUND}, decay)
        add(_gloss_scores(wn, sense, owner, prefixes), decay)
        for hypernym in sense.hypernyms():
            add(_gloss_scores(wn, hypernym, owner, prefixes), decay * HYPERNYM_DECAY)
    return scores


def _names_its_noun(verb, noun: str) -> bool:
    """Whether a verb sense derived from `noun` is its use: "broom: sweep with a broom", "peeler".

    Not "floor" -> "knock down with force" (deck, floor), a sense of the verb form only.
    """
    if verb.pos() != 'v':
        return False
    return (noun in _WORD.findall(verb.definition().lower())
            or any(noun in (name + 'er', name + 'r', name + 'or') for name in verb.lemma_names()))


def listed_noun_scores(wn, listed: Dict[str, Dict[str, Sequence[str]]]) -> Dict[str, dict]:
    """Return noun -> class scores of the listed tools / objects and their kinds (docstring)."""
    scores: Dict[str, Dict[str, float]] = {}

    def add(noun: str, label: str, score: float) -> None:
        found = scores.setdefault(noun, {})
        found[label] = max(found.get(label, 0.0), round(score, 3))
    for label, kinds in listed.items():
        for kind, base in (('tools', LISTED_TOOL), ('objects', LISTED_OBJECT)):
            for entry in kinds.get(kind, ()):
                name = entry.replace(' ', '_')
                add(name, label, base)
                frontier = [(s, 0) for s in wn.synsets(name, 'n')[:1]]
                while frontier:
                    synset, depth = frontier.pop(0)
                    for lemma in synset.lemma_names():
                        rank = wn.synsets(lemma, 'n').index(synset)
                        if rank < NOUN_SENSES:
                            add(lemma.lower(), label,
                                base * LISTED_DECAY ** depth * SENSE_DECAY ** rank)
                    if depth < LISTED_DEPTH:
                        frontier += [(h, depth + 1) for h in
                                     synset.hyponyms() + synset.instance_hyponyms()]
    return scores


def listed_gloss_scores(wn, listed: Dict[str, Dict[str, Sequence[str]]]) -> Dict[str, dict]:
    """Return verb -> class scores of verbs whose gloss removes a listed object or uses a tool.

    "shell: remove from the shell", "husk: remove the husks from", "degrease: remove grease
    from", "knife: use a knife on": a listed object within `LISTED_GLOSS_WINDOW` words after
    one of `_REMOVE`, a listed tool after one of those or of `_USE`, in one of the first
    `VERB_SENSES` senses; score `GLOSS` x `SENSE_DECAY` per sense rank. Not "fry: cook on a hot
    surface", "bread: cover with crumbs" (no removal of the object).
    """
    owner = {entry.replace(' ', '_'): (label, _REMOVE | (_USE if kind == 'tools' else set()))
             for label, kinds in listed.items()
             for kind in ('objects', 'tools') for entry in kinds.get(kind, ())}
    scores: Dict[str, Dict[str, float]] = {}
    for verb in wn.all_lemma_names('v'):
        for rank, sense in enumerate(wn.synsets(verb, 'v')[:VERB_SENSES]):
            words = _WORD.findall(sense.definition().lower())
            for i, word in enumerate(words):
                noun = word if word in owner else wn.morphy(word, 'n')
                if noun not in owner or not set(
                        words[max(i - LISTED_GLOSS_WINDOW, 0):i]) & owner[noun][1]:
                    continue
                found, label = scores.setdefault(verb, {}), owner[noun][0]
                found[label] = max(found.get(label, 0.0), round(GLOSS * SENSE_DECAY ** rank, 3))
    return scores


def build_tables(class_words: Dict[str, Sequence[str]], cache: Path,
                 listed: Optional[Dict[str, Dict[str, Sequence[str]]]] = None) -> dict:
    """Return the cue tables for `class_words` (label -> verb and synonyms) and `listed` nouns.

    `listed`: label -> {'tools': [...], 'objects': [...]} (config/activities.yaml).
    """
    wn = open_wordnet(cache)
    owner = {w.replace(' ', '_'): label for label, words in class_words.items() for w in words}
    prefixes = {w[:3] for w in owner}
    verbs = {}
    for verb in wn.all_lemma_names('v'):
        found = verb_scores(wn, verb, owner, prefixes)
        if found and verb not in owner:
            verbs[verb] = found
    related = set(verbs) | set(owner)
    nouns = {}
    for noun in wn.all_lemma_names('n'):
        found = noun_scores(wn, noun, owner, prefixes)
        if found:
            nouns[noun] = found
    associated = association_tables(owner, wn)
    associated['v'] = {verb: found for verb, found in associated['v'].items()
                       if not _confident_first_sense(wn, verb)}
    foods = sorted(n for n in wn.all_lemma_names('n')
                   if any(s.lexname() in FOOD_LEXNAMES for s in wn.synsets(n, 'n')[:NOUN_SENSES]))
    food_set = set(foods)
    associated['n'] = {noun: found for noun, found in associated['n'].items()
                       if noun not in food_set and _worked_thing(wn, noun)}
    for table, extra in ((verbs, associated['v']), (nouns, associated['n'])):
        for word, found in extra.items():
            table.setdefault(word, found)
    nouns.update(listed_noun_scores(wn, listed or {}))
    for verb, found in listed_gloss_scores(wn, listed or {}).items():
        if verb not in owner:
            verbs[verb] = {label: max(score, verbs.get(verb, {}).get(label, 0.0))
                           for label, score in {**verbs.get(verb, {}), **found}.items()}
    other_work = sorted(v for v in wn.all_lemma_names('v')
                        if v not in related and _other_work(wn, v))
    activity = sorted(v for v in wn.all_lemma_names('v') if _acts_on_things(wn, v))
    handling = sorted(v for v in wn.all_lemma_names('v') if _handles_things(wn, v))
    acting_sense = sorted(v for v in wn.all_lemma_names('v')
                          if any(s.lexname() in ACTIVITY_LEXNAMES
                                 for s in wn.synsets(v, 'v')[:ACTING_SENSES]))
    return {'classes': {k: list(v) for k, v in class_words.items()},
            'verbs': verbs, 'nouns': nouns, 'activity_verbs': activity,
            'handling_verbs': sorted(set(handling) - set(activity)),
            'acting_sense_verbs': sorted(set(acting_sense) - set(handling)),
            'wordnet_verbs': sorted(wn.all_lemma_names('v')), 'other_work_verbs': other_work,
            'coverings': sorted(n for n in wn.all_lemma_names('n') if _is_a(wn, n, COVERINGS)),
            'foods': foods,
            'rotary_verbs': sorted(v for v in wn.all_lemma_names('v') if _rotary(wn, v)),
            'cookware': sorted(n for n in wn.all_lemma_names('n') if _is_a(wn, n, COOKWARE)),
            'flat_shapes': sorted({lemma.name() for name in FLAT_SHAPES
                                   for lemma in wn.synset(name).lemmas()})}


def _other_work(wn, verb: str) -> bool:
    """Whether one of the first `OTHER_WORK_SENSES` senses of `verb` cooks or heats."""
    return any(set(OTHER_WORK) & {s.name() for path in sense.hypernym_paths() for s in path}
               for sense in wn.synsets(verb, 'v')[:OTHER_WORK_SENSES])


def _rotary(wn, verb: str) -> bool:
    """Whether one of the first `ACTING_SENSES` senses of `verb` turns or circles (`ROTARY`)."""
    return any(set(ROTARY) & {s.name() for path in sense.hypernym_paths() for s in path}
               for sense in wn.synsets(verb, 'v')[:ACTING_SENSES]
               if sense.lexname() == 'verb.motion')


def _worked_thing(wn, noun: str) -> bool:
    """Whether `noun` may take an association score (`PHYSICAL_LEXNAMES`, `NOT_WORKED_ON`)."""
    senses = wn.synsets(noun, 'n')
    return (bool(senses) and senses[0].lexname() in PHYSICAL_LEXNAMES
            and not _is_a(wn, noun, NOT_WORKED_ON, ()))


def _is_a(wn, noun: str, kinds, not_kinds=NOT_COVERINGS) -> bool:
    """Whether one of the first `NOUN_SENSES` senses of `noun` is a kind of `kinds`."""
    for sense in wn.synsets(noun, 'n')[:NOUN_SENSES]:
        above = {s.name() for path in sense.hypernym_paths() for s in path}
        if set(kinds) & above and not set(not_kinds) & above:
            return True
    return False


def _forms(word: str, pos: str) -> set:
    """Return the word forms of a noun ('n': plurals) or verb ('v': inflections) lemma."""
    from avar_ros.core.data.spoken_lines import verb_forms
    if pos == 'v':
        return set(verb_forms(word).values())
    plural = word[:-1] + 'ies' if word.endswith('y') else word + 's'
    return {word, plural, word + 'es'}


def association_tables(owner: Dict[str, str], wn) -> Dict[str, dict]:
    """Return {'n': nouns, 'v': verbs}: word -> class scores by dictionary co-occurrence.

    Every one-word WordNet lemma that is no class word, scored as the module docstring says.
    """
    import scipy.sparse as sparse
    from spacy.lang.en.stop_words import STOP_WORDS

    from avar_ros.core.audio.fasttext_model import GCIDE_FILE, gcide_lines, wordnet_lines
    lines = list(wordnet_lines()) + (list(gcide_lines()) if GCIDE_FILE.is_file() else [])
    vocabulary, rows, columns = {}, [], []
    for i, line in enumerate(lines):
        for token in set(line.split()):
            rows.append(i)
            columns.append(vocabulary.setdefault(token, len(vocabulary)))
    paragraphs = sparse.csr_matrix((np.ones(len(rows), np.float32), (rows, columns)),
                                   shape=(len(lines), len(vocabulary)))

    def occurs(lemmas, pos, groups=None):
        """Paragraphs x lemmas (or x groups of them): 1 where a form of one occurs."""
        pairs = [(vocabulary[f], j if groups is None else groups[j])
                 for j, lemma in enumerate(lemmas) for f in _forms(lemma, pos) if f in vocabulary]
        width = len(lemmas) if groups is None else max(groups) + 1
        select = sparse.csr_matrix((np.ones(len(pairs), np.float32), tuple(zip(*pairs))),
                                   shape=(len(vocabulary), width))
        found = (paragraphs @ select).tocsc()
        found.data[:] = 1.0
        return found
    labels = sorted(set(owner.values()))
    words = sorted(owner)
    classes = occurs(words, 'v', [labels.index(owner[w]) for w in words])
    per_class = np.asarray(classes.sum(0)).ravel()
    out = {}
    for pos in ('n', 'v'):
        lemmas = sorted({w for w in wn.all_lemma_names(pos)
                         if '_' not in w and w not in owner and w not in STOP_WORDS})
        found = occurs(lemmas, pos)
        counts = np.asarray(found.sum(0)).ravel()
        shared = np.asarray((found.T @ classes).todense())
        ochiai = shared / np.sqrt(np.maximum(counts, 1)[:, None] * np.maximum(per_class, 1))
        share = ochiai / np.maximum(ochiai.sum(1, keepdims=True), 1e-12)
        lift = shared * len(lines) / (np.maximum(counts, 1)[:, None] * np.maximum(per_class, 1))
        beyond_chance = np.clip(np.log(np.maximum(lift, 1e-9)) / np.log(ASSOC_LIFT), 0.0, 1.0)
        scores = (ASSOC_BASE * share * beyond_chance
                  * (1 - np.exp(-shared.sum(1, keepdims=True) / ASSOC_COUNT)))
        out[pos] = {lemma: {labels[k]: round(float(row[k]), 3)
                            for k in np.flatnonzero(row >= ASSOC_KEEP)}
                    for lemma, row in zip(lemmas, scores) if row.max() >= ASSOC_KEEP}
    for pos in ('n', 'v'):  # second order: through the words of the gloss ("ladle: a spoon ...")
        lemmas = {w for w in wn.all_lemma_names(pos)
                  if '_' not in w and w not in owner and w not in STOP_WORDS}
        for lemma in sorted(lemmas - set(out[pos])):
            found: Dict[str, float] = {}
            for sense in wn.synsets(lemma, pos)[:NOUN_SENSES]:
                for word in _WORD.findall(sense.definition().lower()):
                    base = wn.morphy(word, 'n') or word
                    for label, score in out['n'].get(base, {}).items():
                        found[label] = max(found.get(label, 0.0), round(score * ASSOC_GLOSS, 3))
            if found and max(found.values()) >= ASSOC_KEEP:
                out[pos][lemma] = found
    return out


def _confident_first_sense(wn, verb: str) -> bool:
    """Whether most tagged uses of `verb` are its first sense (`CONFIDENT_SHARE`, SemCor).

    "roast: cook with dry heat" (4 of 4), "toast" (5 of 6), "bake" (6 of 8): a verb WordNet
    relates to no class by such a sense is what it says, other kitchen work; its dictionary
    association with a class ("toast" beside "slice") is left out.
    """
    counts = [sum(lemma.count() for lemma in s.lemmas() if lemma.name() == verb)
              for s in wn.synsets(verb, 'v')]
    return bool(counts) and counts[0] >= max(CONFIDENT_COUNT, CONFIDENT_SHARE * sum(counts))


def _handles_things(wn, verb: str) -> bool:
    senses = wn.synsets(verb, 'v')
    if not senses or (senses[0].lexname() in NOT_ACTING_LEXNAMES
                      and _confident_first_sense(wn, verb)):
        return False
    return any(s.lexname() in ACTIVITY_LEXNAMES for s in senses[:ACTING_SENSES])


def _acts_on_things(wn, verb: str) -> bool:
    if not _handles_things(wn, verb):
        return False
    first = wn.synsets(verb, 'v')[0]
    return not set(PLACING) & {s.name() for path in first.hypernym_paths() for s in path}


class WordNetCues:
    """The cue tables of one class list, read from the cache (built in a child process)."""

    def __init__(self, labels: Sequence[str], tables):
        """Index `tables` (`compact(build_tables(...))`, or its saved file) by `labels`."""
        self.labels = tuple(labels)
        order = [list(tables['labels']).index(label) for label in self.labels]

        def vectors(kind):  # one float32 matrix and a row index: the tables hold 10^4-10^5 words
            rows = {str(word): i for i, word in enumerate(tables[f'{kind}_words'])}
            return rows, np.asarray(tables[f'{kind}_scores'], np.float32)[:, order]
        self._verbs = vectors('verb')
        self._nouns = vectors('noun')
        self._activity_verbs = frozenset(str(v) for v in tables['activity_verbs'])
        self._wordnet_verbs = frozenset(str(v) for v in tables['wordnet_verbs'])
        self._handling_verbs = frozenset(str(v) for v in tables['handling_verbs'])
        self._other_work = frozenset(str(v) for v in tables['other_work_verbs'])
        self._acting_sense = frozenset(str(v) for v in tables['acting_sense_verbs'])
        self.coverings = frozenset(str(v) for v in tables['coverings'])
        self.foods = frozenset(str(v) for v in tables['foods'])
        self.rotary = frozenset(str(v) for v in tables['rotary_verbs'])
        self.cookware = frozenset(str(v) for v in tables['cookware'])
        self.flat_shapes = frozenset(str(v) for v in tables['flat_shapes'])

    @staticmethod
    def _path(activities, cache: Optional[Path]):
        spec = {'words': {a.label: [a.verb, *a.synonyms] for a in activities},
                'listed': {a.label: {'tools': list(a.tools), 'objects': list(a.objects)}
                           for a in activities if a.tools or a.objects}}
        source = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:12]  # the rules
        classes = hashlib.sha256(json.dumps(spec).encode()).hexdigest()[:12]
        return Path(cache or default_cache()), f'{source}-{classes}', spec

    @classmethod
    def cached(cls, activities, cache: Optional[Path] = None) -> Optional['WordNetCues']:
        """Return the cues of `activities` when the cache holds them, else None (no build)."""
        cache, key, _ = cls._path(activities, cache)
        path = cache / f'cues-{key}.npz'
        if not path.is_file():
            return None
        with np.load(path) as tables:
            return cls([a.label for a in activities], tables)

    @classmethod
    def load(cls, activities, cache: Optional[Path] = None) -> 'WordNetCues':
        """Return the cues of `activities` (ActivityClass list), building them when missing.

        Raises:
            FileNotFoundError: WordNet is not installed.
            RuntimeError: the child process that builds the tables failed (its output is named).
        """
        found = cls.cached(activities, cache)
        if found is not None:
            return found
        cache, key, classes = cls._path(activities, cache)
        path, spec = cache / f'cues-{key}.npz', cache / f'classes-{key}.json'
        cache.mkdir(parents=True, exist_ok=True)
        spec.write_text(json.dumps(classes))
        done = subprocess.run([sys.executable, '-m', 'avar_ros.core.audio.wordnet',
                               str(spec), str(path)], capture_output=True, text=True)
        if done.returncode != 0 or not path.is_file():
            raise RuntimeError(f'building the WordNet cues failed: {done.stderr[-2000:]}')
        for stale in cache.glob('cues-*'):  # tables of older rules (and formats)
            if not stale.name.startswith(f'cues-{key.split("-")[0]}-'):
                stale.unlink(missing_ok=True)
        with np.load(path) as tables:
            return cls([a.label for a in activities], tables)

    def verb(self, lemma: str) -> Optional[np.ndarray]:
        """Return the class scores of an unlisted verb, or None when WordNet relates it to none."""
        row = self._verbs[0].get(lemma)
        return None if row is None else self._verbs[1][row]

    def noun(self, terms: Iterable[str]) -> Optional[np.ndarray]:
        """Return the class scores of the first of `terms` (compound first) WordNet relates."""
        for term in terms:
            if term in self._nouns[0]:
                return self._nouns[1][self._nouns[0][term]]
        return None

    def knows_verb(self, lemma: str) -> bool:
        """Whether WordNet has `lemma` as a verb."""
        return lemma in self._wordnet_verbs

    def handles_things(self, lemma: str) -> bool:
        """Whether `lemma` moves or places a thing (`PLACING`): its tool may name the activity."""
        return lemma in self._handling_verbs

    def other_work(self, lemma: str) -> bool:
        """Whether `lemma` cooks or heats (`OTHER_WORK`) and WordNet relates it to no class."""
        return lemma in self._other_work

    def acts_on_food(self, lemma: str) -> bool:
        """Whether `lemma` has a sense that acts on things, though its first is no action.

        With a food as its object that sense is the one meant ("shape the dough": not
        "influence").
        """
        return lemma in self._acting_sense

    def acts_on_things(self, lemma: str) -> bool:
        """Whether `lemma` is a verb whose object or tool may name the activity."""
        return lemma in self._activity_verbs


def compact(tables: dict) -> dict:
    """Return `build_tables` output as arrays: words and one score matrix per kind, then labels."""
    labels = sorted(tables['classes'])
    out = {'labels': np.array(labels), 'activity_verbs': np.array(tables['activity_verbs']),
           'wordnet_verbs': np.array(tables['wordnet_verbs']),
           'handling_verbs': np.array(tables['handling_verbs'])}
    for kind in ('other_work_verbs', 'coverings', 'foods', 'acting_sense_verbs', 'rotary_verbs',
                 'cookware', 'flat_shapes'):
        out[kind] = np.array(tables[kind])
    for kind, table in (('verb', tables['verbs']), ('noun', tables['nouns'])):
        scores = np.zeros((len(table), len(labels)), np.float32)
        for i, found in enumerate(table.values()):
            for label, score in found.items():
                scores[i, labels.index(label)] = score
        out[f'{kind}_words'], out[f'{kind}_scores'] = np.array(list(table)), scores
    return out


def main(argv=None) -> int:
    """Build a cue table: `python -m avar_ros.core.audio.wordnet CLASSES.json OUT.npz`.

    CLASSES.json: {"words": {label: [verb, synonyms...]}, "listed": {label: {tools, objects}}}.
    """
    spec, out = (argv or sys.argv[1:])[:2]
    classes = json.loads(Path(spec).read_text())
    tables = compact(build_tables(classes['words'], Path(out).parent, classes['listed']))
    partial = Path(f'{out}.partial-{os.getpid()}')
    with open(partial, 'wb') as f:
        np.savez(f, **tables)
    partial.replace(out)
    Path(spec).unlink(missing_ok=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
