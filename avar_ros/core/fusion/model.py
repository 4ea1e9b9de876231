"""The fusion model: per-class weights of the two sources, numpy inference, a pickle-free file.

File format, as for vision models: `<stem>.npz` holds the arrays `w_audio` and `w_vision` (C,)
float64 (no pickles); the readable `<stem>.json` beside it holds `format`, `version`, `classes`
(the class list, in the order of the weights), `audio_temperature` (the softmax temperature of the
audio model's cosine similarities, fitted with the fusion), the weights again for reading, the
sha256 of the .npz, and free-form `info` (how it was trained, its metrics).

The file is the one source of the audio temperature: the audio node reads it from there
(`read_audio_temperature`), since the weights were fitted on p_a at that temperature.
"""
import hashlib
import json
import math
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from avar_ros.core.activities import Prediction

FORMAT = 'avar_fusion'
FORMAT_VERSION = 1
# The one default of the audio temperature, used where no fitted one exists (untrained unit
# weights, the start of `avar train fusion`): cosine similarities differ by ~0.1-0.5 between
# classes, so 0.05 turns them into a usable distribution (a plain softmax, T = 1, is nearly
# uniform).
DEFAULT_AUDIO_TEMPERATURE = 0.05
# Tolerance on sum(p) = 1 (the vectors travel as float32).
SUM_TOLERANCE = 1e-3


def softmax(logits: np.ndarray) -> np.ndarray:
    """Return the softmax over the last axis, numerically stable."""
    z = np.asarray(logits, dtype=np.float64)
    z = np.exp(z - z.max(axis=-1, keepdims=True))
    return z / z.sum(axis=-1, keepdims=True)


def probability_problem(labels: Sequence[str], probabilities: Sequence[float]) -> Optional[str]:
    """Return why `probabilities` is not a distribution over `labels`, or None when it is."""
    p = np.asarray(probabilities, dtype=np.float64)
    if len(labels) == 0 or p.shape != (len(labels),):
        return f'{p.size} probabilities for {len(labels)} labels'
    if not np.all(np.isfinite(p)):
        return 'probabilities contain NaN or infinity'
    if np.any(p < 0.0):
        return 'probabilities contain negative values'
    if abs(p.sum() - 1.0) > SUM_TOLERANCE:
        return f'probabilities sum to {p.sum():.4f}, not 1'
    return None


class FusionModel:
    """Per-class weights w_a, w_v (C,) over one class list; fuses probability vectors."""

    def __init__(self, labels: Sequence[str], w_audio, w_vision,
                 audio_temperature: float = DEFAULT_AUDIO_TEMPERATURE,
                 info: Optional[dict] = None):
        """Check shapes and keep the weights.

        Raises:
            ValueError: empty or repeated labels, weights not of shape (C,), non-finite values.
        """
        self.labels = tuple(str(label) for label in labels)
        if not self.labels or len(set(self.labels)) != len(self.labels):
            raise ValueError(f'fusion labels must be unique and non-empty, got {list(labels)}')
        self.w_audio = np.asarray(w_audio, dtype=np.float64)
        self.w_vision = np.asarray(w_vision, dtype=np.float64)
        for name, w in (('w_audio', self.w_audio), ('w_vision', self.w_vision)):
            if w.shape != (len(self.labels),) or not np.all(np.isfinite(w)):
                raise ValueError(f'{name} must hold {len(self.labels)} finite weights, '
                                 f'got shape {w.shape}')
        if not (math.isfinite(audio_temperature) and audio_temperature > 0):
            raise ValueError(f'audio_temperature must be > 0, got {audio_temperature}')
        self.audio_temperature = float(audio_temperature)
        self.info = dict(info or {})

    @classmethod
    def unit(cls, labels: Sequence[str], info: Optional[dict] = None) -> 'FusionModel':
        """Return the untrained model: all weights one (the thesis's initialisation)."""
        ones = np.ones(len(labels))
        return cls(labels, ones, ones.copy(), info=info or {'trained': False})

    def fuse(self, p_vision, p_audio=None) -> np.ndarray:
        """Return p_f = softmax(w_a * p_a + w_v * p_v).

        Args:
            p_vision: (C,) or (N, C) vision probabilities.
            p_audio: same shape, or None for no speech (p_a = 0); zero rows also mean no speech.

        Returns:
            (C,) or (N, C) fused probabilities.
        """
        logits = self.w_vision * np.asarray(p_vision, dtype=np.float64)
        if p_audio is not None:
            logits = logits + self.w_audio * np.asarray(p_audio, dtype=np.float64)
        return softmax(logits)

    def predict(self, p_vision, p_audio=None, reject_below: float = 0.0) -> Prediction:
        """Return the fused Prediction of one sample; UNKNOWN if confidence < `reject_below`."""
        return Prediction.from_probabilities(self.labels, self.fuse(p_vision, p_audio),
                                             reject_below)

    def check_labels(self, labels: Sequence[str], source: str) -> None:
        """Raise ValueError unless `labels` equals this model's class list (same order).

        Args:
            labels: the class list of an input or a model file.
            source: what the labels belong to ("vision model", "audio input"), named in the error.
        """
        if tuple(labels) != self.labels:
            raise ValueError(f'class list of the {source} {list(labels)} differs from the fusion '
                             f'model\'s {list(self.labels)}; retrain the fusion '
                             '(`avar train fusion`) with the same class list')

    def save(self, path) -> Path:
        """Write `path` (.npz) and its .json (see the module docstring); return `path`."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, 'wb') as f:
            np.savez(f, w_audio=self.w_audio, w_vision=self.w_vision)
        header = {'format': FORMAT, 'version': FORMAT_VERSION, 'classes': list(self.labels),
                  'audio_temperature': self.audio_temperature,
                  'weights': {'file': path.name, 'sha256': _sha256(path),
                              'w_audio': self.w_audio.round(4).tolist(),
                              'w_vision': self.w_vision.round(4).tolist()},
                  'info': self.info}
        config_path(path).write_text(json.dumps(header, indent=1) + '\n')
        return path

    @classmethod
    def load(cls, path, vision_labels: Optional[Sequence[str]] = None,
             audio_labels: Optional[Sequence[str]] = None) -> 'FusionModel':
        """Read a model file pair; check its classes against the vision and audio class lists.

        Raises:
            FileNotFoundError: the .npz or its .json is missing.
            ValueError: not a fusion model, unknown version, corrupt, or a class list mismatch.
        """
        path = Path(path)
        for needed in (path, config_path(path)):
            if not needed.is_file():
                raise FileNotFoundError(f'fusion model {path}: {needed.name} not found')
        try:
            header = json.loads(config_path(path).read_text())
            if header.get('format') != FORMAT or header.get('version') != FORMAT_VERSION:
                raise ValueError(f'expected format {FORMAT} version {FORMAT_VERSION}, got '
                                 f'{header.get("format")} version {header.get("version")}')
            if header.get('weights', {}).get('sha256') != _sha256(path):
                raise ValueError(f'{path.name} does not match the sha256 in its .json')
            with np.load(path, allow_pickle=False) as data:
                w_audio, w_vision = data['w_audio'], data['w_vision']
            model = cls(header['classes'], w_audio, w_vision, header['audio_temperature'],
                        header.get('info'))
        except (OSError, KeyError, TypeError, ValueError, AttributeError) as err:
            raise ValueError(f'fusion model {path}: not a valid fusion model ({err})') from None
        if vision_labels is not None:
            model.check_labels(vision_labels, 'vision model')
        if audio_labels is not None:
            model.check_labels(audio_labels, 'audio model')
        return model


def read_audio_temperature(path) -> float:
    """Return the audio temperature stored in the fusion model file `path` (.npz or its .json).

    Raises:
        FileNotFoundError, ValueError: as `FusionModel.load`.
    """
    return FusionModel.load(Path(path).with_suffix('.npz')).audio_temperature


def config_path(path) -> Path:
    """Return the JSON path that belongs to the weights file `path` (same stem)."""
    return Path(path).with_suffix('.json')


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
