"""The offline fastText model: corpus from Debian's dict-gcide and wordnet-base, training, caching.

No pretrained English vectors can be downloaded here, so setup trains one from the dictionary text
that two Debian packages ship (about 7 M tokens). The model is cached outside the repository and
rebuilt only when its key changes: the hash of the corpus files, the training parameters and
`BUILD_VERSION`. A JSON sidecar next to the model records the key, the package versions, the token
count and the training time.

Determinism: the corpus is byte-identical for identical package files and fastText's seed is
fixed, but fastText trains with lock-free parallel SGD, so with `thread > 1` two builds are not
bit-identical (their vectors agree closely; the evaluation figures move by a line or two).
`thread=1` (`avar build-fasttext --threads 1`) makes the build bit-reproducible at about twice
the time.
"""
import gzip
import hashlib
import itertools
import json
import re
import subprocess
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Dict, Iterable, Iterator, Sequence, Tuple

BUILD_VERSION = 2  # bump when the corpus extraction changes

GCIDE_FILE = Path('/usr/share/dictd/gcide.dict.dz')
WORDNET_DIR = Path('/usr/share/wordnet')
WORDNET_FILES = tuple(WORDNET_DIR / f'data.{pos}' for pos in ('noun', 'verb', 'adj', 'adv'))
DEBIAN_PACKAGES = ('dict-gcide', 'wordnet-base')
HOW_TO_BUILD = ('build it with `bash scripts/setup.sh` (or `avar build-fasttext --output PATH`), '
                'or pass the path of another fastText .bin model, e.g. cc.en.300.bin')

_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?")
# GCIDE markup: headword syllables between backslashes with the pronunciation after them,
# "\Sweep\ (sw[=e]p)", bracketed etymology and source tags like [1913 Webster], --Author.
_GCIDE_NOISE = re.compile(r'\\[^\\\n]*\\(?:\s*\([^)\n]*\))?|\[[^\]\n]*\]|--[A-Z][\w.]*')


@dataclass(frozen=True)
class TrainingParameters:
    """fastText unsupervised training parameters (see fasttext.train_unsupervised)."""

    model: str = 'skipgram'
    dim: int = 100
    epoch: int = 5
    lr: float = 0.05
    ws: int = 5
    minCount: int = 3
    minn: int = 3
    maxn: int = 6
    bucket: int = 200000  # sub-word hash buckets; 200000 x 100-d keeps the file near 160 MB
    thread: int = 2  # fastText's own seed stays at its default 0 (the wheel does not expose it)


def tokens(text: str) -> list:
    """Return the lowercase word tokens of `text` (letters, inner apostrophes)."""
    return _TOKEN.findall(text.lower())


def gcide_lines(path: Path = GCIDE_FILE) -> Iterator[str]:
    """Yield one tokenised line per paragraph of the GCIDE dictionary (headword, definitions)."""
    with gzip.open(path, 'rt', encoding='utf-8', errors='replace') as f:
        paragraph = []
        for line in itertools.chain(f, ['']):  # the empty line ends the last paragraph
            if line.strip():
                paragraph.append(line)
                continue
            words = tokens(_GCIDE_NOISE.sub(' ', ' '.join(paragraph)))
            if len(words) > 1:
                yield ' '.join(words)
            paragraph = []


def wordnet_lines(paths: Sequence[Path] = WORDNET_FILES) -> Iterator[str]:
    """Yield one line per WordNet synset: its words, then its gloss with the example sentences."""
    for path in paths:
        with open(path, encoding='utf-8', errors='replace') as f:
            for line in f:
                if line.startswith('  ') or '|' not in line:
                    continue  # licence header
                fields, gloss = line.split('|', 1)
                parts = fields.split()
                count = int(parts[3], 16)
                words = [parts[4 + 2 * i].replace('_', ' ') for i in range(count)]
                text = tokens(' '.join(words) + ' ' + gloss)
                if len(text) > 1:
                    yield ' '.join(text)


def write_corpus(path: Path, sources: Iterable[Iterator[str]]) -> int:
    """Write the lines of every source to `path`; return the number of tokens written."""
    count = 0
    with open(path, 'w', encoding='utf-8') as f:
        for source in sources:
            for line in source:
                f.write(line + '\n')
                count += line.count(' ') + 1
    return count


def file_sha256(paths: Sequence[Path]) -> Dict[str, str]:
    """Return {path: sha256 hex} of the corpus files."""
    return {str(p): hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths}


def debian_versions(packages: Sequence[str] = DEBIAN_PACKAGES) -> Dict[str, str]:
    """Return the installed versions of the Debian corpus packages ('missing' if not installed)."""
    versions = {}
    for name in packages:
        result = subprocess.run(['dpkg-query', '-W', '-f=${Version}', name],
                                capture_output=True, text=True, check=False)
        versions[name] = result.stdout.strip() if result.returncode == 0 else 'missing'
    return versions


def build_key(corpus_files: Sequence[Path], params: TrainingParameters) -> str:
    """Return the hash that decides whether a cached model is still valid."""
    content = json.dumps({'files': file_sha256(corpus_files), 'params': asdict(params),
                          'version': BUILD_VERSION}, sort_keys=True)
    return hashlib.sha256(content.encode()).hexdigest()


def sidecar_path(model_path: Path) -> Path:
    """Return the JSON sidecar (stamp + provenance) next to a model file."""
    return Path(model_path).with_suffix('.json')


def is_current(model_path: Path, key: str) -> bool:
    """Whether `model_path` exists and its sidecar records `key`."""
    try:
        return (Path(model_path).is_file()
                and json.loads(sidecar_path(model_path).read_text()).get('key') == key)
    except (OSError, ValueError):
        return False


def build_model(model_path: Path, params: TrainingParameters = TrainingParameters(),
                corpus: str = 'gcide+wordnet', force: bool = False,
                log=print) -> Tuple[bool, dict]:
    """Build the fastText model at `model_path` unless the cached one has the same key.

    Args:
        model_path: where the .bin goes; its .json sidecar lies next to it.
        params: fastText training parameters.
        corpus: 'gcide+wordnet' (the default model) or 'wordnet' (a smaller alternative model).
        force: train even when the cached model is current.
        log: receives progress lines.

    Returns:
        (whether it was trained now, the sidecar dict).

    Raises:
        FileNotFoundError: a corpus file is missing (install the Debian packages).
    """
    import fasttext

    files = {'gcide+wordnet': (GCIDE_FILE, *WORDNET_FILES), 'wordnet': WORDNET_FILES}[corpus]
    missing = [str(p) for p in files if not Path(p).is_file()]
    if missing:
        raise FileNotFoundError(f'corpus files missing: {missing}; install them with '
                                f'`apt-get install -y {" ".join(DEBIAN_PACKAGES)}`')
    model_path = Path(model_path)
    key = build_key(files, params)
    if not force and is_current(model_path, key):
        return False, json.loads(sidecar_path(model_path).read_text())
    model_path.parent.mkdir(parents=True, exist_ok=True)
    corpus_path = model_path.with_suffix('.corpus.txt')
    sources = [wordnet_lines(WORDNET_FILES)]
    if GCIDE_FILE in files:
        sources.insert(0, gcide_lines(GCIDE_FILE))
    n_tokens = write_corpus(corpus_path, sources)
    log(f'[fasttext] training on {n_tokens} tokens ({corpus}) -> {model_path}')
    start = time.monotonic()
    model = fasttext.train_unsupervised(str(corpus_path), verbose=0, **asdict(params))
    seconds = time.monotonic() - start
    partial = model_path.with_suffix('.partial')
    model.save_model(str(partial))
    partial.replace(model_path)
    corpus_path.unlink()
    sidecar = {'key': key, 'corpus': corpus, 'tokens': n_tokens, 'vocabulary': len(model.words),
               'train_seconds': round(seconds, 1), 'params': asdict(params),
               'build_version': BUILD_VERSION, 'debian_packages': debian_versions(),
               'corpus_sha256': file_sha256(files),
               'reproducible': params.thread == 1}
    sidecar_path(model_path).write_text(json.dumps(sidecar, indent=2) + '\n')
    log(f'[fasttext] trained in {seconds:.0f} s, vocabulary {len(model.words)}')
    return True, sidecar
