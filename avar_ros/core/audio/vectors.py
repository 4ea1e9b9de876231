"""Word vectors of a fastText .bin model, served from a compact 8-bit copy.

fastText's own loader holds the whole input matrix (vocabulary + sub-word buckets) as float32 in
memory, about 200 MB for the offline model. `FastTextVectors` instead converts the .bin once into a
cached int8 matrix with one float32 scale per row (max |value| / 127; `.npy` files, memory-mapped:
only the rows of the words looked up become resident, 29 MB when all are) and the vocabulary, and
computes a word's vector as fastText does: the mean of the rows of the word itself (when in the
vocabulary) and of its character n-grams (`<word>`, minn..maxn UTF-8 characters, FNV-1a hash
modulo the bucket count). Every sub-word bucket is kept, so unknown words still get vectors; the
8-bit rows change cosines with fastText's own vectors by under 1e-4.
"""
import hashlib
import json
import os
import shutil
import struct
from pathlib import Path
from typing import Iterator, List

import numpy as np

from avar_ros.core.audio.fasttext_model import HOW_TO_BUILD

FASTTEXT_MAGIC = 793712314  # first int32 of a fastText .bin (fasttext.cc FILEFORMAT_MAGIC_INT32)
END_OF_SENTENCE = '</s>'  # fastText's EOS word: it has no n-grams (Dictionary::initNgrams)
COMPACT_VERSION = 2  # bump when the compact layout changes


def compact_dir(path: Path) -> Path:
    """Return the cache folder of the compact copy of the .bin at `path` (keyed by its stat)."""
    stat = path.stat()
    key = hashlib.sha256(f'{path.resolve()}:{stat.st_size}:{stat.st_mtime_ns}:'
                         f'{COMPACT_VERSION}'.encode()).hexdigest()[:16]
    cache = Path(os.environ.get('AVAR_CACHE', Path.home() / '.cache' / 'avar_ros'))
    return cache / 'fasttext' / 'compact' / f'{path.stem}-{key}'


def _check_header(path: Path) -> None:
    try:
        with open(path, 'rb') as f:
            magic, = struct.unpack('<i', f.read(4))
    except (OSError, struct.error) as err:
        raise ValueError(f'fastText model {path} is unreadable ({err}): {HOW_TO_BUILD}') from None
    if magic != FASTTEXT_MAGIC:
        raise ValueError(f'{path} is not a fastText .bin model (bad header): {HOW_TO_BUILD}')


def build_compact(path: Path, folder: Path) -> None:
    """Write the int8 input matrix, its row scales, the vocabulary and the n-gram settings."""
    import fasttext
    fasttext.FastText.eprint = lambda *args, **kwargs: None  # silence its API-change warning
    try:
        model = fasttext.load_model(str(path))
    except (ValueError, RuntimeError, MemoryError) as err:
        raise ValueError(f'fastText model {path} is unreadable ({err}): {HOW_TO_BUILD}') from None
    args = model.f.getArgs()
    partial = folder.with_name(f'{folder.name}.partial-{os.getpid()}')
    partial.mkdir(parents=True, exist_ok=True)
    matrix = model.get_input_matrix()
    scale = np.abs(matrix).max(axis=1) / 127.0
    scale[scale == 0] = 1.0
    np.save(partial / 'matrix.npy', np.round(matrix / scale[:, None]).astype(np.int8))
    np.save(partial / 'scale.npy', scale.astype(np.float32))
    del matrix
    (partial / 'words.txt').write_text('\n'.join(model.words) + '\n', encoding='utf-8')
    (partial / 'meta.json').write_text(json.dumps({
        'source': str(path), 'dim': model.get_dimension(), 'minn': args.minn,
        'maxn': args.maxn, 'bucket': args.bucket, 'words': len(model.words),
        'version': COMPACT_VERSION}, indent=1) + '\n')
    del model
    try:
        partial.rename(folder)
    except OSError:  # another process finished the same copy first
        shutil.rmtree(partial)


def fnv1a(data: bytes) -> int:
    """Return fastText's 32-bit FNV-1a hash of `data` (bytes sign-extended, as its int8 cast)."""
    h = 2166136261
    for byte in data:
        h = ((h ^ (byte | 0xFFFFFF00 if byte >= 0x80 else byte)) * 16777619) & 0xFFFFFFFF
    return h


def char_ngrams(word: str, minn: int, maxn: int) -> Iterator[bytes]:
    """Yield the UTF-8 character n-grams of `<word>` that fastText hashes (computeSubwords)."""
    chars = list('<' + word + '>')
    for i in range(len(chars)):
        for n in range(1, maxn + 1):
            if i + n > len(chars):
                break
            if n >= minn and not (n == 1 and (i == 0 or i + n == len(chars))):
                yield ''.join(chars[i:i + n]).encode('utf-8')


class FastTextVectors:
    """Word vectors of a fastText model; `vector(word)` returns a unit-length float64 vector."""

    def __init__(self, path):
        """Load the compact copy of the model at `path`, converting the .bin on first use.

        Raises:
            FileNotFoundError: no file at `path` (the message says how to build one).
            ValueError: the file is not a fastText .bin model or cannot be read.
        """
        path = Path(path).expanduser()
        if not path.is_file():
            raise FileNotFoundError(f'fastText model {path} not found: {HOW_TO_BUILD}')
        _check_header(path)
        folder = compact_dir(path)
        if not (folder / 'meta.json').is_file():
            build_compact(path, folder)
        meta = json.loads((folder / 'meta.json').read_text())
        self.path = path
        self.compact = folder
        self.dim = int(meta['dim'])
        self._minn, self._maxn, self._bucket = meta['minn'], meta['maxn'], meta['bucket']
        self._matrix = np.load(folder / 'matrix.npy', mmap_mode='r')
        self._scale = np.load(folder / 'scale.npy', mmap_mode='r')
        words = (folder / 'words.txt').read_text(encoding='utf-8').split('\n')[:meta['words']]
        self._ids = {word: i for i, word in enumerate(words)}

    def subword_ids(self, word: str) -> List[int]:
        """Return the matrix rows of `word`: its own (when known), then its n-grams' buckets."""
        n_words = len(self._ids)
        rows = [self._ids[word]] if word in self._ids else []
        if self._maxn > 0 and word != END_OF_SENTENCE:
            rows += [n_words + fnv1a(g) % self._bucket
                     for g in char_ngrams(word, self._minn, self._maxn)]
        return rows

    def vector(self, word: str) -> np.ndarray:
        """Return the unit-length vector of `word` (zeros when it has no known n-gram)."""
        rows = self.subword_ids(word)
        if not rows:
            return np.zeros(self.dim)
        rows = sorted(rows)
        v = (self._matrix[rows] * self._scale[rows, None].astype(np.float64)).mean(axis=0)
        norm = np.linalg.norm(v)
        return v / norm if norm > 0 else v
