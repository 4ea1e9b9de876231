"""Word vectors from a fastText .bin model (sub-word n-grams give every word a vector)."""
import struct
from pathlib import Path

import numpy as np

from avar_ros.core.audio.fasttext_model import HOW_TO_BUILD

FASTTEXT_MAGIC = 793712314  # first int32 of a fastText .bin (fasttext.cc FILEFORMAT_MAGIC_INT32)


class FastTextVectors:
    """Word vectors of a fastText model; `vector(word)` returns a unit-length float64 vector."""

    def __init__(self, path):
        """Load the model at `path`.

        Raises:
            FileNotFoundError: no file at `path` (the message says how to build one).
            ValueError: the file is not a fastText .bin model or cannot be read.
        """
        path = Path(path).expanduser()
        if not path.is_file():
            raise FileNotFoundError(f'fastText model {path} not found: {HOW_TO_BUILD}')
        try:
            with open(path, 'rb') as f:
                magic, = struct.unpack('<i', f.read(4))
        except (OSError, struct.error) as err:
            raise ValueError(
                f'fastText model {path} is unreadable ({err}): {HOW_TO_BUILD}') from None
        if magic != FASTTEXT_MAGIC:
            raise ValueError(f'{path} is not a fastText .bin model (bad header): {HOW_TO_BUILD}')
        import fasttext
        fasttext.FastText.eprint = lambda *args, **kwargs: None  # silence its API-change warning
        try:
            self._model = fasttext.load_model(str(path))
        except (ValueError, RuntimeError, MemoryError) as err:
            raise ValueError(
                f'fastText model {path} is unreadable ({err}): {HOW_TO_BUILD}') from None
        self.path = path
        self.dim = self._model.get_dimension()

    def vector(self, word: str) -> np.ndarray:
        """Return the unit-length vector of `word` (zeros when it has no known n-gram)."""
        v = np.asarray(self._model.get_word_vector(word), dtype=np.float64)
        norm = np.linalg.norm(v)
        return v / norm if norm > 0 else v
