"""The audio classifier: utterance -> content verb -> word vector -> cosine per class -> softmax.

As in the thesis, with its gaps closed: the verb comes through light-verb resolution (verbs.py),
the softmax has a temperature (cosines lie in [-1, 1], so a plain softmax over them is nearly
uniform), a class may list synonyms (its similarity is the maximum over its words), and the
answer is "unknown" when the best similarity stays below `min_similarity`.

A class word anywhere: when the content verb is no class word, a class word (verb or synonym, in
any inflection: "diced", "sweeping") that may be a verb wherever it stands in the utterance takes
its place, the first in text order (`VerbExtraction.mentions`): speech transcripts are noisy
("Alright, type a gun, dice, and miss in." -> dice, "I'm not calling on needing sweeping." ->
sweep). Such words heading a noun phrase or modifying a noun ("the sweeping brush", "a bread
roll", "is it clean") do not count. One-word class words only. A class word that modifies the
noun of a tool ("the peeling knife", "a wiping cloth") names its class as a tool noun does, as in
a WordNet compound (`COMPOUND`), also where WordNet lacks the compound. Failing that, a word in
no English lemma table one typing slip (`one_slip`) away from a form of a class word is read as
it ("stirr the soup", "wisk the eggs"; written lines have typos; "peal" is a word and stays). So
is a noun in no such table one slip from a listed tool or object ("do the flor": the floor).

Verbs no class lists (with `cues`, WordNet's tables of wordnet.py): an unlisted verb's similarity
with a class is its WordNet score (julienne is a manner of cutting), or for a verb WordNet does
not know, the larger of that and its cosine.
Tool and object nouns score by the `tools` and `objects` lists of config/activities.yaml (their
kinds too, by WordNet: a cleaver is a knife), else by WordNet's cues; a noun whose compound or
head is a class word names that class ("the peeling knife", "the balloon whisk").
The tool and object nouns of the parse count beside an unlisted verb, per class the larger of
the two ("twirl the spoon in the soup": twirl is no manner of stirring, the spoon is a stirring
tool; a noisy-or that added them up let "open the fridge", "fill the pot" through); after a
generic verb (`GENERIC_VERBS`: use, work, do, make, keep, ...) or with no verb at all they alone
decide ("I'm working with the rolling pin", "now the peeler"), and a generic verb without them
scores 0 ("it is getting late"). Nouns count only after a verb that acts on or turns things (or
a generic one): "buy a knife", "love this whisk" name no activity, nor do "pass me the knife",
"who used my knife" (verbs.py gives no nouns there). A listed verb always wins, since it scores 1.
Other kitchen work: an unlisted verb that cooks or heats and that WordNet relates to no class
("I'm frying the onions", "toasting the bread") scores 0 for every class, nouns included. A
covering (skin, jacket, casing, wrapper) taken off a food, or a food taken out of one ("take the
casings off the sausages", "slip the tomatoes out of their jackets"), names the class that lists
coverings among its objects (`covering_class`); foods worked into each other or put together
("work the butter into the flour", "throw the slaw together") name the class WordNet relates
"combine" to (`COMBINING`); a food turned round ("swirl the hot milk", "move the lentils
about", "keep the polenta moving") names the class most of whose listed tools are cookware
(`rotating_class`: stir with pan, pot, saucepan); a listed object brought to a flat shape
("get the pastry thin", "make the chapatis thinner", "level the puff pastry") names the class
of "flatten" (`FLATTENING`). Besides the generic verbs, a verb with a particle
that deals with a thing (`GENERIC_PHRASES`: "see to", "sort out") and a moving verb kept going
("keep the sauce moving") let their nouns decide, and so does a mess looked at ("look at the
state of this floor, where's the dustpan"). When the content verb names nothing, the nouns
of the utterance's sentences without a verb may ("You left the counter smeary. Cloth."). The
recogniser's
confidence c in the transcript weighs the answer: p = c * softmax(s / T) + (1 - c) / C, i.e. with
probability 1 - c the transcript was misheard and says nothing (`weigh_by_confidence`).

What yields no answer (`AudioResult.prediction is None`, `reason` says why): empty or whitespace
text ('empty'), no letters at all, e.g. only emoji ('no_words'), mostly non-English words
('not_english'), no verb ('no_verb'). A verb that resembles no class yields an "unknown" answer.
Replacement characters of invalid UTF-8 are dropped and text over `max_chars` is cut at a word
boundary before parsing; both are noted in `AudioResult.notes`, as is a confidence outside
[0, 1] ('invalid_confidence': NaN counts as 1, the value when the recogniser gives none; others are
clipped).
"""
import math
from dataclasses import dataclass, field
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import UNKNOWN, ActivityClass, Prediction
from avar_ros.core.audio.verbs import VerbExtractor
from avar_ros.core.audio.wordnet import COMPOUND, LISTED_OBJECT, LISTED_TOOL, WordNetCues
from avar_ros.core.data.spoken_lines import verb_forms
from avar_ros.core.fusion.model import DEFAULT_AUDIO_TEMPERATURE

REPLACEMENT_CHARACTER = '\ufffd'  # what ROS's UTF-8 decoder puts for invalid bytes
# Verbs that say one works on something without saying how: their tool or object may decide.
GENERIC_VERBS = frozenset({'use', 'work', 'do', 'handle', 'deal', 'tackle', 'finish', 'continue',
                           'start', 'get', 'go', 'prepare', 'take care', 'be', 'time', 'make',
                           'keep', 'take', 'run'})
# Verbs with a particle that say one deals with something: "see to the floor", "sort it out".
GENERIC_PHRASES = frozenset({('see', 'to'), ('tend', 'to'), ('attend', 'to'), ('sort', 'out'),
                             ('look', 'after')})
MESS = 'state'  # "look at the state of the floor": its nouns say what needs doing
NOUN_DECAY = 0.9  # weight of each further tool / object noun relative to the one before
COMBINING = 'combine'  # foods put together are combined: the class WordNet relates this verb to
FLATTENING = 'flatten'  # a dough made thin, flat or even is flattened: the class of this verb
MIN_COVERINGS = 2  # listed coverings that make a class the one of taking coverings off
MIN_COOKWARE = 2  # listed cookware tools that make a class the one of turning food round


@dataclass(frozen=True)
class AudioResult:
    """The answer for one utterance: prediction (None = no evidence), verb and similarities."""

    prediction: Optional[Prediction]
    verb: Optional[str] = None
    similarities: Dict[str, float] = field(default_factory=dict)
    reason: Optional[str] = None  # why there is no prediction
    cue: Optional[str] = None  # the tool / object noun that decided, when the verb did not
    notes: Tuple[str, ...] = ()  # 'invalid_utf8', 'truncated', 'invalid_confidence'


def listed_nouns(activities: Sequence[ActivityClass]) -> Dict[str, np.ndarray]:
    """Return noun term ('rolling_pin', singular and plural) -> class scores of the listed ones.

    A tool scores `LISTED_TOOL` with its activity, an object `LISTED_OBJECT`; the table serves the
    words WordNet lacks ("worktop"); WordNetCues holds them and their kinds too.
    """
    out: Dict[str, np.ndarray] = {}
    for i, a in enumerate(activities):
        for words, score in ((a.tools, LISTED_TOOL), (a.objects, LISTED_OBJECT)):
            for word in words:
                term = word.lower().replace(' ', '_')
                for form in {term, term + 's', term[:-1] if term.endswith('s') else term}:
                    row = out.setdefault(form, np.zeros(len(activities), np.float32))
                    row[i] = max(row[i], score)
    return out


def covering_class(activities: Sequence[ActivityClass], cues: WordNetCues) -> Optional[int]:
    """Return the class most of whose listed objects are coverings (peel: skin, husk, pod).

    None when no class lists `MIN_COVERINGS` of them.
    """
    return _most_listed([a.objects for a in activities], cues.coverings, MIN_COVERINGS)


def rotating_class(activities: Sequence[ActivityClass], cues: WordNetCues) -> Optional[int]:
    """Return the class most of whose listed tools are cookware (stir: pan, pot, saucepan).

    None when no class lists `MIN_COOKWARE` of them.
    """
    return _most_listed([a.tools for a in activities], cues.cookware, MIN_COOKWARE)


def _most_listed(lists, kinds, least: int) -> Optional[int]:
    """Return the index of the list holding most words of `kinds`, if at least `least`."""
    counts = [sum(w.lower().replace(' ', '_') in kinds for w in words) for words in lists]
    best = int(np.argmax(counts)) if counts else 0
    return best if counts and counts[best] >= least else None


def one_slip(typed: str, word: str) -> bool:
    """Whether `typed` is `word` with one letter added, dropped, changed or two swapped.

    Neither word may be shorter than 3 letters, nor both shorter than 4 ("cit" is no "cut")
    but for two letters swapped ("mxi" is "mix").
    """
    if typed == word or min(len(typed), len(word)) < 3:
        return False
    if len(typed) == len(word):
        diff = [i for i, (a, b) in enumerate(zip(typed, word)) if a != b]
        swapped = (len(diff) == 2 and diff[1] == diff[0] + 1
                   and typed[diff[0]] == word[diff[1]] and typed[diff[1]] == word[diff[0]])
        return swapped or len(diff) == 1 and len(word) >= 4
    if max(len(typed), len(word)) < 4:
        return False
    short, long = sorted((typed, word), key=len)
    if len(long) - len(short) != 1:
        return False
    return any(long[:i] + long[i + 1:] == short for i in range(len(long)))


def softmax(x: np.ndarray, temperature: float) -> np.ndarray:
    """Return the softmax of x / temperature, computed without overflow."""
    z = np.asarray(x, dtype=np.float64) / temperature
    e = np.exp(z - z.max())
    return e / e.sum()


def weigh_by_confidence(probabilities, confidence):
    """Return c * p + (1 - c) / C: an unsure transcript moves p towards uniform.

    Plain arithmetic, so it serves numpy arrays and torch tensors alike (training uses it too).

    Args:
        probabilities: (..., C) probability vectors.
        confidence: recogniser confidence in [0, 1], a scalar or (..., 1).
    """
    return confidence * probabilities + (1.0 - confidence) / probabilities.shape[-1]


def clip_confidence(confidence: float) -> Tuple[float, bool]:
    """Return the confidence clipped to [0, 1] (NaN -> 1: unknown) and whether it was invalid."""
    if math.isnan(confidence):
        return 1.0, True
    return min(max(confidence, 0.0), 1.0), not 0.0 <= confidence <= 1.0


class AudioClassifier:
    """Classifies utterances by the similarity of their content verb with each class's verbs."""

    def __init__(self, vectors, activities: Sequence[ActivityClass],
                 temperature: float = DEFAULT_AUDIO_TEMPERATURE,
                 min_similarity: float = 0.5, max_chars: int = 2000,
                 resolve_light_verbs: bool = True, use_synonyms: bool = True,
                 extractor: Optional[VerbExtractor] = None,
                 cues: Optional[WordNetCues] = None):
        """Precompute the class-word vectors.

        Args:
            vectors: an object with `vector(word) -> unit np.ndarray` (FastTextVectors).
            activities: the classes; each is scored by its verb and synonyms.
            temperature: softmax temperature over cosine similarities (> 0; smaller = sharper);
                the fusion model file holds the fitted one.
            min_similarity: below this best cosine similarity the answer is "unknown".
            max_chars: longer text is cut to this many characters before parsing.
            resolve_light_verbs: follow "going to / want to X" down to X (VerbExtractor).
            use_synonyms: score a class by the max over its verb and synonyms, else its verb only.
            extractor: a VerbExtractor to share (its own setting wins over resolve_light_verbs).
            cues: WordNet cues of these activities, for verbs no class lists (None: cosine only).
        """
        if temperature <= 0:
            raise ValueError(f'temperature must be > 0, got {temperature}')
        self.vectors = vectors
        self.labels = tuple(a.label for a in activities)
        self.temperature = float(temperature)
        self.min_similarity = float(min_similarity)
        self.max_chars = int(max_chars)
        self.extractor = extractor or VerbExtractor(resolve_light_verbs)
        self._class_words = [(a.verb, *a.synonyms) if use_synonyms else (a.verb,)
                             for a in activities]
        self._class_vectors = [np.stack([vectors.vector(w) for w in words])
                               for words in self._class_words]
        self._listed = frozenset(w for words in self._class_words for w in words)
        self._word_class = {w: i for i, words in enumerate(self._class_words) for w in words}
        self._forms = {form: word for word in sorted(self._listed) if ' ' not in word
                       for form in verb_forms(word).values()}
        self._listed_nouns = listed_nouns(activities)
        if cues is not None and cues.labels != self.labels:
            raise ValueError(f'WordNet cues over {list(cues.labels)}, classes {list(self.labels)}')
        self.cues = cues
        self._covering_class = None if cues is None else covering_class(activities, cues)
        self._rotating_class = None if cues is None else rotating_class(activities, cues)
        self._combining_class = self._verb_class(COMBINING, min_similarity)
        self._flattening_class = self._verb_class(FLATTENING, min_similarity)

    def _verb_class(self, verb: str, min_similarity: float) -> Optional[int]:
        """Return the class that lists `verb` or that WordNet relates it to, if any."""
        if self.cues is None:
            return None
        if verb in self._word_class:
            return self._word_class[verb]
        scores = self.cues.verb(verb)
        return (int(np.argmax(scores)) if scores is not None and scores.max() >= min_similarity
                else None)

    def similarities(self, verb: str) -> np.ndarray:
        """Return the similarity of `verb` with each class.

        That is the cosine (max over the class's words); with cues, an unlisted verb WordNet knows
        takes its WordNet score alone (0 where WordNet relates it to no class: "fry", "toast"
        are near "cut" in the vectors), one it does not know the larger of the two.
        """
        v = self.vectors.vector(verb)
        sims = np.array([float(np.max(m @ v)) for m in self._class_vectors])
        if not self.cues or verb in self._listed:
            return sims
        related = self.cues.verb(verb)
        if self.cues.knows_verb(verb):
            return np.zeros(len(sims)) if related is None else related
        return sims if related is None else np.maximum(sims, related)

    def wordnet_lemma(self, verb: Optional[str]) -> Optional[str]:
        """Return the WordNet verb that spaCy's lemma of a rare form misses ("butterflie").

        Unknown to WordNet, the lemma is tried with a final -ie as -y, with -e added or dropped.
        """
        if verb is None or self.cues is None or self.cues.knows_verb(verb):
            return verb
        tries = [verb[:-2] + 'y'] if verb.endswith('ie') else []
        tries += [verb[:-1]] if verb.endswith('e') else [verb + 'e']
        return next((t for t in tries if self.cues.knows_verb(t)), verb)

    def class_word(self, mentions) -> Optional[str]:
        """Return the class word of the first of `mentions` ((form, lemma) pairs) that is one."""
        for form, lemma in mentions:
            word = self._forms.get(form) or self._forms.get(lemma)
            if word:
                return word
        return None

    def misspelt_class_word(self, unknown) -> Optional[str]:
        """Return the class word one of the `unknown` words is a typing slip of (first wins)."""
        for typed in unknown:
            for form, word in self._forms.items():
                if one_slip(typed, form):
                    return word
        return None

    def spelt_right(self, objects, unknown):
        """Return `objects` with each noun in no English table read as a listed one a slip away.

        "do the flor": the floor; a noun no listed tool or object is one slip from stays.
        """
        def right(terms):
            if terms[-1] not in unknown:
                return terms
            return next(((noun,) for noun in self._listed_nouns if one_slip(terms[-1], noun)),
                        terms)
        return tuple(right(terms) for terms in objects)

    def _compound_class(self, term: str) -> Optional[np.ndarray]:
        """Return COMPOUND for the class whose word is part of a compound ("peeling_knife").

        The head itself counts too ("the balloon whisk": not WordNet's whisk, a small broom).
        """
        for part in term.split('_'):
            word = self._forms.get(part)
            if word is not None:
                scores = np.zeros(len(self.labels), np.float32)
                scores[self._word_class[word]] = COMPOUND
                return scores
        return None

    def object_similarities(self, verb: Optional[str], objects, instruments: int = 0,
                            path: bool = False) -> Tuple[Optional[np.ndarray], Optional[str]]:
        """Return the scores of the tool / object nouns, and the term of the strongest one.

        Each noun with a score counts, the later ones weakened by `NOUN_DECAY` per place (tools
        first, then objects, then the places they lie on); only after a verb that acts on things,
        a generic verb or no verb (module docstring). After a verb that moves or places things
        ("going round the pot with the ladle", "run the pin over the dough") only the first
        `instruments` nouns, the tools it is done with, count.
        """
        if self.cues is None:
            return None, None
        if not (verb is None or verb in GENERIC_VERBS or self.cues.acts_on_things(verb)
                or path or self.cues.acts_on_food(verb)
                and any(terms[-1] in self.cues.foods for terms in objects[instruments:])):
            if not self.cues.handles_things(verb):
                return None, None
            objects = objects[:instruments]
        best, term, place = None, None, 0
        for terms in objects:
            scores = self._listed_nouns.get(terms[0], self._compound_class(terms[0]))
            if scores is None:
                scores = next((found for found in (self._listed_nouns.get(t, self.cues.noun((t,)))
                                                   for t in terms) if found is not None), None)
            if scores is None:
                continue
            scores = scores * NOUN_DECAY ** place
            place += 1
            if best is None or scores.max() > best.max():
                term = terms[0]
            best = scores if best is None else np.maximum(best, scores)
        return best, term

    def _surfaces_first(self, extraction):
        """Return the nouns with Y of "X off Y" right after the tools, when Y is no food.

        What comes off a surface says less than the surface ("get the tea rings off the coffee
        table": rings are no pieces to cut, the table is wiped).
        """
        objects, tools = extraction.objects, extraction.instruments
        if self.cues is None:
            return objects
        sources = [t for t in extraction.taken_from if t in objects[tools:]
                   and t[-1] not in self.cues.foods]
        return objects[:tools] + tuple(sources) + tuple(o for o in objects[tools:]
                                                        if o not in sources)

    def covering_similarities(self, extraction) -> Optional[np.ndarray]:
        """Return `LISTED_OBJECT` for the covering class when a covering comes off, else None.

        A covering (WordNet: covering.n.01 / .02 but a lid or cap) comes off a food or off
        nothing named ("take the casings off the sausages", "the beetroots need their jackets
        taking off"), a thing that is no food comes off a food ("pull the stringy bits off the
        rhubarb", "take the heads off the prawns"), or a thing comes out of a covering ("slip
        the tomatoes out of their jackets").
        """
        if self._covering_class is None:
            return None
        covered = any(t in self.cues.coverings for terms in extraction.out_of for t in terms[-1:])
        taken = [terms[-1] for terms in extraction.taken_off]
        sources = [terms[-1] for terms in extraction.taken_from]
        off_food = any(t in self.cues.foods for t in sources)
        if not (covered or any(t in self.cues.coverings for t in taken)
                and (not sources or off_food)
                or off_food and taken and not any(t in self.cues.foods for t in taken)):
            return None
        return self._listed_object_of(self._covering_class)

    def combining_similarities(self, extraction, verb: Optional[str]) -> Optional[np.ndarray]:
        """Return `LISTED_OBJECT` for the class of `COMBINING` when foods are put together.

        Foods worked into or through each other ("work the butter into the flour", "fold the
        cream through the curd"), or put together ("chuck the eggs and milk together"), after a
        verb that acts on or moves things, or a generic one; else None.
        """
        if self._combining_class is None or not self._works_or_moves(verb):
            return None
        for group in extraction.joined:
            if sum(terms[-1] in self.cues.foods for terms in group) >= min(2, len(group)):
                return self._listed_object_of(self._combining_class)
        return None

    def rotating_similarities(self, extraction, verb: Optional[str]) -> Optional[np.ndarray]:
        """Return `LISTED_OBJECT` for the class of `rotating_class` when a food goes round.

        A verb that turns or circles (WordNet: swirl, twirl, circle), a verb that acts on or
        moves things moving its object round ("move the lentils about", "swish the lentils
        round") or kept going ("keep the polenta moving"), on a food ("move the pan around"
        moves no food); else None.
        """
        if self._rotating_class is None:
            return None
        if not (verb in self.cues.rotary or self._works_or_moves(verb)
                and (extraction.goes_round or extraction.kept_going)):
            return None
        if any(terms[-1] in self.cues.foods for terms in extraction.objects):
            return self._listed_object_of(self._rotating_class)
        return None

    def flattening_similarities(self, extraction, verb: Optional[str]) -> Optional[np.ndarray]:
        """Return `LISTED_OBJECT` for the class of `FLATTENING` when its object is made flat.

        The verb or an adjective that modifies no noun is a flat shape (WordNet: thin, flat,
        level, even): "make the chapatis thinner", "the pastry needs to be thinner", "level the
        puff pastry"; its things (the objects, and the nouns of the sentences with such an
        adjective) hold a listed object of that class and none of another ("the gravy is too
        thin" says nothing of flattening; nor does a food alone: "get the onions nice and thin").
        """
        if self._flattening_class is None or not (
                verb in self.cues.flat_shapes
                or any(shape in self.cues.flat_shapes for shape in extraction.shapes)):
            return None
        things = extraction.objects + extraction.shaped
        listed = [next((self._listed_nouns[t] for t in terms if t in self._listed_nouns), None)
                  for terms in things]
        classes = {int(np.argmax(scores)) for scores in listed if scores is not None}
        if classes != {self._flattening_class}:
            return None
        return self._listed_object_of(self._flattening_class)

    def _works_or_moves(self, verb: Optional[str]) -> bool:
        """Whether `verb` acts on or moves things, is generic, or is missing (nouns alone)."""
        return (verb is None or verb in GENERIC_VERBS or self.cues.acts_on_things(verb)
                or self.cues.handles_things(verb))

    def _listed_object_of(self, index: int) -> np.ndarray:
        """Return scores of `LISTED_OBJECT` for class `index` and 0 for the others."""
        scores = np.zeros(len(self.labels))
        scores[index] = LISTED_OBJECT
        return scores

    def _answer(self, sims: np.ndarray) -> str:
        best = int(np.argmax(sims))
        return self.labels[best] if sims[best] >= self.min_similarity else UNKNOWN

    def predict(self, sims: np.ndarray, confidence: float = 1.0) -> Prediction:
        """Return the prediction from class similarities, heard with `confidence`."""
        p = weigh_by_confidence(softmax(sims, self.temperature), confidence)
        return Prediction(self.labels, p, self._answer(sims), float(p.max()))

    def classify(self, text: str, confidence: float = 1.0) -> AudioResult:
        """Return the answer for one transcribed utterance (see the module docstring).

        Args:
            text: the transcript.
            confidence: the recogniser's confidence in it (1 = sure or unknown).
        """
        notes = []
        confidence, invalid = clip_confidence(float(confidence))
        if invalid:
            notes.append('invalid_confidence')
        if REPLACEMENT_CHARACTER in text:
            notes.append('invalid_utf8')
            text = text.replace(REPLACEMENT_CHARACTER, ' ')
        text = text.strip()
        if len(text) > self.max_chars:
            notes.append('truncated')
            cut = text[:self.max_chars]
            text = cut.rsplit(None, 1)[0] if ' ' in cut else cut
        if not text:
            return AudioResult(None, reason='empty', notes=tuple(notes))
        extraction = self.extractor.extract(text)
        verb = extraction.verb
        if verb not in self._listed:
            verb = (self.class_word(extraction.mentions)
                    or self.misspelt_class_word(extraction.unknown) or self.wordnet_lemma(verb))
        sims = None if verb is None else self.similarities(verb)
        mess = verb == 'look' and any(terms[0] == MESS for terms in extraction.objects)
        generic = (verb in GENERIC_VERBS or mess
                   or any((verb, p) in GENERIC_PHRASES for p in extraction.particles)
                   or (extraction.kept_going and self.cues is not None
                       and self.cues.handles_things(verb)))
        other_work = (self.cues is not None and verb not in self._listed and not generic
                      and self.cues.other_work(verb))  # "I'm frying the onions"
        if self.cues is not None and verb not in self._listed and (generic or other_work):
            sims = np.zeros(len(self.labels))  # "it is getting late": its cosine says nothing
        cue = None
        if verb not in self._listed and not other_work:
            objects = self.spelt_right(self._surfaces_first(extraction), extraction.unknown)
            found, cue = self.object_similarities(
                None if generic else verb,
                tuple(terms for terms in objects if not (mess and terms[0] == MESS)),
                extraction.instruments, extraction.path)
            for extra in (self.covering_similarities(extraction),
                          self.combining_similarities(extraction, None if generic else verb),
                          self.rotating_similarities(extraction, verb),
                          self.flattening_similarities(extraction, verb)):
                if extra is not None:
                    found = extra if found is None else np.maximum(found, extra)
            if found is not None:  # a generic verb says nothing: its nouns alone decide
                alone = None if verb is None or generic else sims
                sims = found if alone is None else np.maximum(alone, found)
                if alone is not None and self._answer(alone) == self._answer(sims):
                    cue = None  # the verb alone gives the same answer
        if (sims is not None and not other_work and extraction.loose
                and self._answer(sims) == UNKNOWN):  # "You left the counter smeary. Cloth."
            found, loose_cue = self.object_similarities(None, extraction.loose)
            merged = None if found is None else np.maximum(sims, found)
            if merged is not None and self._answer(merged) != UNKNOWN:
                sims, cue = merged, loose_cue
        if sims is None:
            return AudioResult(None, reason=extraction.reason, notes=tuple(notes))
        return AudioResult(self.predict(sims, confidence), verb,
                           dict(zip(self.labels, (float(s) for s in sims))), cue=cue,
                           notes=tuple(notes))
