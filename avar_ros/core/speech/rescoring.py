"""A second look at a transcript that names no activity: near words replaced by activity verbs.

Whisper tiny.en hears many activity verbs of noisy synthetic speech as a word that sounds alike
("feel" for "peel", "punished" for "polished", "nice" for "dice"). When a transcript holds no
form of an activity verb, `candidates` proposes the transcripts in which one word, or two
neighbouring words, are replaced by a verb form that sounds alike (`similarity` of rough
phonetic keys); the recogniser then scores each against the audio with Whisper's own token
probabilities and keeps the best one when it is at most a margin less likely than what the
decoder found (see WhisperRecogniser.rescore_margin). `slot_rewrites` proposes, besides, every
activity word in each verb slot ("I will _", "let me _", the first word of a clause), inflected
like the word heard there, for verbs heard as a word that does not sound alike ("turn" for
"stir"); the recogniser keeps the few the decoder finds likeliest there.
"""
import re
from typing import Dict, Iterable, List, Sequence, Tuple

from avar_ros.core.data.spoken_lines import verb_forms

# Spellings of one sound, in the order they are replaced (then doubled letters are merged and
# every vowel group becomes 'a'). A soft c and a silent final e stay as spelt: keys that knew
# them, or that merged voiced and voiceless consonants, proposed worse rewrites on the tuning
# lines.
_SOUNDS = (('ph', 'f'), ('ck', 'k'), ('qu', 'kw'), ('sh', 'S'), ('ch', 'C'), ('th', 'T'),
           ('ng', 'N'), ('wh', 'w'), ('x', 'ks'), ('c', 'k'), ('z', 's'), ('y', 'i'))
# Words after which a verb is expected: "I will _", "let me _", "to _", "I'm _", "she _".
VERB_CUES = frozenset("to will i'll i i'm im i've i'd we we're we've we'll you you'll they "
                      "they'll he she am are let let's me please gonna should must can could "
                      "just now then keep begin".split())
# Words no rewrite replaces: articles, pronouns, auxiliaries, prepositions, conjunctions and
# discourse markers are heard as such; rewriting them ("Well, I" -> "peel,", "Right, we're" ->
# "wipe, we're", "be" -> "beat") took the places of the content words that were misheard.
FUNCTION_WORDS = (VERB_CUES - {'keep', 'begin'}) | frozenset(
    "a an the my your his her its our their it it's this that these those there here what who "
    "is was were be been being do does did have has had would shall may might of in on at for "
    "with from by up out off into and or but so if not no yes oh okay ok alright right all "
    "well hmm um first next".split())


def phonetic_key(text: str) -> str:
    """Return a rough phonetic key of `text`: consonant sounds kept, vowel groups as 'a'."""
    key = re.sub(r'[^a-z]', '', text.lower())
    for spelling, sound in _SOUNDS:
        key = key.replace(spelling, sound)
    key = re.sub(r'(.)\1+', r'\1', key)
    return re.sub(r'[aeiou]+', 'a', key)


def edit_distance(a: Sequence, b: Sequence) -> int:
    """Return the edit distance of two sequences (substitutions + insertions + deletions)."""
    row = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, y in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (x != y))
    return row[-1]


def similarity(a: str, b: str) -> float:
    """Return 1 - edit distance / length of the longer phonetic key (1 = they sound alike)."""
    ka, kb = phonetic_key(a), phonetic_key(b)
    return 1.0 - edit_distance(ka, kb) / max(len(ka), len(kb), 1)


def activity_forms(words: Iterable[Tuple[str, Sequence[str]]]) -> Dict[str, str]:
    """Return every form of the verbs and synonyms (-s, -ing, -ed, ...) -> its base word."""
    forms: Dict[str, str] = {}
    for verb, synonyms in words:
        for word in (verb, *synonyms):
            word = word.strip().lower()
            for form in verb_forms(word).values() if word else ():
                forms.setdefault(form, word)
    return forms


def _plain(text: str) -> List[str]:
    return re.findall(r"[a-z0-9']+", text.lower().replace('’', "'"))


def names_a_form(text: str, forms: Dict[str, str]) -> bool:
    """Whether `text` holds one of `forms` as whole words."""
    padded = f" {' '.join(_plain(text))} "
    return any(f' {form} ' in padded for form in forms)


def candidates(text: str, forms: Dict[str, str], min_similarity: float = 0.5,
               limit: int = 24, spans: Sequence[int] = (1, 2)) -> List[str]:
    """Return up to `limit` rewrites of `text`, each with one word run replaced by a verb form.

    A run of `spans` words, none of them in FUNCTION_WORDS, is replaced by a form whose
    `similarity` to it is at least `min_similarity`; the rewrites come most similar first
    (one-word runs, then earlier ones, first among equals), each once. Punctuation around the
    run is kept.
    """
    tokens = text.split()
    plain = [''.join(_plain(t)) for t in tokens]
    scored = []
    for length in spans:
        for i in range(len(tokens) - length + 1):
            run = ''.join(plain[i:i + length])
            if not run or any(w in FUNCTION_WORDS for w in plain[i:i + length]):
                continue
            lead = re.match(r"^[^\w']*", tokens[i]).group(0)
            trail = re.search(r"[^\w']*$", tokens[i + length - 1]).group(0)
            for form in forms:
                score = similarity(run, form)
                if score >= min_similarity:
                    rewrite = ' '.join(tokens[:i] + [lead + form + trail] + tokens[i + length:])
                    scored.append((-score, length, len(scored), rewrite))
    out: List[str] = []
    for *_, rewrite in sorted(scored):
        if rewrite not in out:
            out.append(rewrite)
            if len(out) == limit:
                break
    return out


def inflected_like(heard: str, word: str) -> str:
    """Return `word` inflected like the word `heard`: -ing, -ed (past), -s (third) or the base."""
    if heard.endswith('ing'):
        kind = 'ing'
    elif heard.endswith('ed'):
        kind = 'past'
    elif heard.endswith('s') and not heard.endswith('ss'):
        kind = 'third'
    else:
        kind = 'base'
    return verb_forms(word)[kind]


def slot_rewrites(text: str, forms: Dict[str, str]) -> List[str]:
    """Return the rewrites of `text` with each activity word in each verb slot.

    A verb slot is a word (not in FUNCTION_WORDS) after a word of VERB_CUES, or the first word
    of the text or of a clause (after ',' or '.'); the word put in is inflected like the
    word it replaces. Punctuation around it is kept; rewrites come slot by slot, each once.
    """
    tokens = text.split()
    plain = [''.join(_plain(t)) for t in tokens]
    out: List[str] = []
    for i, word in enumerate(plain):
        if not word or word in FUNCTION_WORDS or not (
                i == 0 or plain[i - 1] in VERB_CUES or tokens[i - 1].endswith((',', '.'))):
            continue
        lead = re.match(r"^[^\w']*", tokens[i]).group(0)
        trail = re.search(r"[^\w']*$", tokens[i]).group(0)
        for base in sorted(set(forms.values())):
            form = inflected_like(word, base)
            rewrite = ' '.join(tokens[:i] + [lead + form + trail] + tokens[i + 1:])
            if form != word and rewrite not in out:
                out.append(rewrite)
    return out
