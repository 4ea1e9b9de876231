"""Vision model files: weight arrays in `<stem>.npz` and a readable `<stem>.json` beside it.

Framework-neutral (plain float32 arrays named as the torch state_dict, never pickles). The JSON
holds everything needed to use the weights: class list, n_frames, window duration and hop, whether
the skeletons are 3D, feature normalisation, the resolved configuration, a format version, the
sha256 of the weights file, and how the model was trained. Loading checks all of it.
"""
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List

import numpy as np

from avar_ros.core.vision.config import parameter_shapes, validate_config
from avar_ros.core.vision.graph import NUM_NODE_FEATURES

FORMAT = 'avar_vision_model'
FORMAT_VERSION = 1
ARCHS = ('gn', 'stgcn')   # graph network (default; files without 'arch'), ST-GCN (stgcn.py)


@dataclass
class VisionModel:
    """A trained visual model and everything needed to apply it.

    Attributes:
        config: resolved graph-network configuration (see `config.resolve_config`).
        classes: class labels, in the order of the logits.
        n_frames: time steps a window is resampled to.
        window_duration: seconds of skeletons per window.
        hop: seconds between windows when serving.
        is_3d: whether the model expects metric 3D skeletons.
        feature_mean, feature_std: (9,) normalisation of the node features.
        weights: name -> float32 array.
        info: training record (seed, data, metrics, times); free-form JSON.
        open_set: open-set head (prototypes, score, threshold, enrolled classes) as written by
            `openset.OpenSetHead.to_json`; empty when none was fitted. Optional in the file.
        arch: 'gn' (graph network) or 'stgcn' (the ST-GCN anchor, torch only).
    """

    config: dict
    classes: List[str]
    n_frames: int
    window_duration: float
    hop: float
    is_3d: bool
    feature_mean: np.ndarray
    feature_std: np.ndarray
    weights: Dict[str, np.ndarray]
    info: dict = field(default_factory=dict)
    open_set: dict = field(default_factory=dict)
    arch: str = 'gn'


def config_path(path) -> Path:
    """Return the JSON path that belongs to weights file `path` (same stem)."""
    return Path(path).with_suffix('.json')


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def save_model(path, model: VisionModel) -> None:
    """Write `path` (.npz weights) and its .json."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, 'wb') as f:
        np.savez(f, **{k: np.asarray(v, np.float32) for k, v in sorted(model.weights.items())})
    header = {
        'format': FORMAT, 'version': FORMAT_VERSION, 'arch': model.arch,
        'classes': list(model.classes), 'n_frames': int(model.n_frames),
        'window_duration': float(model.window_duration), 'hop': float(model.hop),
        'is_3d': bool(model.is_3d),
        'normalisation': {'mean': [float(v) for v in model.feature_mean],
                          'std': [float(v) for v in model.feature_std]},
        'configuration': model.config,
        'weights': {'file': path.name, 'sha256': _sha256(path)},
        'info': model.info,
    }
    if model.open_set:
        header['open_set'] = model.open_set
    config_path(path).write_text(json.dumps(header, indent=1) + '\n')


def _check_header(h: dict) -> None:
    """Raise ValueError naming the first missing or invalid entry of a model JSON."""
    if h.get('format') != FORMAT:
        raise ValueError(f'format is {h.get("format")!r}, expected {FORMAT!r}')
    if h.get('version') != FORMAT_VERSION:
        raise ValueError(f'format version {h.get("version")!r}, this package reads '
                         f'{FORMAT_VERSION}')
    classes = h.get('classes')
    if (not isinstance(classes, list) or not classes
            or not all(isinstance(c, str) and c for c in classes)
            or len(set(classes)) != len(classes)):
        raise ValueError(f'classes must be a non-empty list of unique labels, got {classes!r}')
    if not isinstance(h.get('n_frames'), int) or h['n_frames'] < 2:
        raise ValueError(f'n_frames must be an integer >= 2, got {h.get("n_frames")!r}')
    for key in ('window_duration', 'hop'):
        if not isinstance(h.get(key), (int, float)) or not h[key] > 0:
            raise ValueError(f'{key} must be > 0 s, got {h.get(key)!r}')
    if not isinstance(h.get('is_3d'), bool):
        raise ValueError(f'is_3d must be true or false, got {h.get("is_3d")!r}')
    norm = h.get('normalisation') or {}
    for key in ('mean', 'std'):
        values = np.asarray(norm.get(key, []), np.float64)
        if values.shape != (NUM_NODE_FEATURES,) or not np.all(np.isfinite(values)):
            raise ValueError(f'normalisation.{key} must be {NUM_NODE_FEATURES} finite numbers')
    if not np.all(np.asarray(norm['std']) > 0):
        raise ValueError('normalisation.std must be > 0')
    if h.get('arch', 'gn') not in ARCHS:
        raise ValueError(f'arch is {h.get("arch")!r}, this package reads {list(ARCHS)}')
    if not isinstance(h.get('configuration'), dict):
        raise ValueError('configuration missing')
    if h.get('arch') == 'stgcn':
        from avar_ros.core.vision.stgcn import validate_stgcn_config
        validate_stgcn_config(h['configuration'])
    else:
        validate_config(h['configuration'])


def load_model(path) -> VisionModel:
    """Read and check a model file pair.

    Raises:
        ValueError: missing, corrupt or mismatched files; the message names the file and the
        problem.
    """
    path = Path(path)
    json_path = config_path(path)
    try:
        header = json.loads(json_path.read_text())
        if not isinstance(header, dict):
            raise ValueError('not a JSON object')
        _check_header(header)
        if header.get('weights', {}).get('sha256') != _sha256(path):
            raise ValueError(f'{path.name} does not match the sha256 recorded in {json_path.name} '
                             f'(corrupt, or weights of another model)')
        with np.load(path, allow_pickle=False) as z:
            weights = {k: z[k] for k in z.files}
    except FileNotFoundError as err:
        raise ValueError(f'vision model {path}: file missing ({err.filename})') from None
    except (OSError, json.JSONDecodeError, KeyError, TypeError, ValueError) as err:
        raise ValueError(f'vision model {path}: {err}') from None
    config, classes, arch = header['configuration'], header['classes'], header.get('arch', 'gn')
    if arch == 'stgcn':
        from avar_ros.core.vision.stgcn import parameter_shapes as stgcn_shapes
        expected = stgcn_shapes(config, len(classes))
    else:
        expected = parameter_shapes(config, len(classes))
    missing = sorted(set(expected) - set(weights))
    extra = sorted(set(weights) - set(expected))
    if missing or extra:
        raise ValueError(f'vision model {path}: weights do not fit configuration '
                         f'{config.get("name")!r} with {len(classes)} classes '
                         f'(missing {missing[:3]}, unexpected {extra[:3]})')
    for name, shape in expected.items():
        if weights[name].shape != shape:
            raise ValueError(f'vision model {path}: {name} has shape {weights[name].shape}, '
                             f'the configuration needs {shape}')
        if weights[name].dtype != np.float32 or not np.all(np.isfinite(weights[name])):
            raise ValueError(f'vision model {path}: {name} is not finite float32')
    norm = header['normalisation']
    return VisionModel(
        config=config, classes=classes, n_frames=header['n_frames'],
        window_duration=float(header['window_duration']), hop=float(header['hop']),
        is_3d=header['is_3d'], feature_mean=np.asarray(norm['mean'], np.float32),
        feature_std=np.asarray(norm['std'], np.float32), weights=weights,
        info=header.get('info', {}), open_set=header.get('open_set') or {}, arch=arch)
