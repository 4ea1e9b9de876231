"""Classify windows of refined skeletons with a vision model file (numpy or torch backend)."""
from typing import Sequence

import numpy as np

from avar_ros.core.activities import Prediction
from avar_ros.core.vision.features import node_features, resample
from avar_ros.core.vision.model_file import VisionModel, load_model

BACKENDS = ('numpy', 'torch')


def softmax(logits: np.ndarray) -> np.ndarray:
    """Return softmax over the last axis, in float64."""
    z = np.asarray(logits, np.float64)
    z = np.exp(z - z.max(-1, keepdims=True))
    return z / z.sum(-1, keepdims=True)


def window_features(model: VisionModel, windows: Sequence[tuple]) -> np.ndarray:
    """Resample windows to the model's n_frames and return their normalised body-frame features.

    Args:
        model: gives n_frames and the normalisation.
        windows: (stamps (F,), joints (F, 25, 4)) pairs, F >= 2.

    Returns:
        (B, n_frames * 25, 9) float32.
    """
    pairs = [resample(stamps, joints, model.n_frames) for stamps, joints in windows]
    return normalised_features(model, np.stack([p[0] for p in pairs]),
                               np.stack([p[1] for p in pairs]))


def normalised_features(model: VisionModel, stamps: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """Return the model's normalised node features (B, N, 9) of resampled windows.

    Args:
        model: gives is_3d and the normalisation.
        stamps: (B, n_frames) seconds.
        joints: (B, n_frames, 25, 4) resampled windows.
    """
    features = node_features(stamps, joints, model.is_3d)
    return ((features - model.feature_mean) / model.feature_std).astype(np.float32)


class VisionClassifier:
    """A loaded model with its inference backend.

    The numpy backend never imports torch (a lean node); the torch one is for comparison and
    training-side evaluation. Both limit BLAS to one thread: at batch 1 threads only contend.
    """

    def __init__(self, model: VisionModel, backend: str = 'numpy'):
        """Build the backend.

        Raises:
            ValueError: unknown backend, or an ST-GCN model on a backend other than torch.
        """
        if backend not in BACKENDS:
            raise ValueError(f'backend must be one of {list(BACKENDS)}, got {backend!r}')
        from threadpoolctl import threadpool_limits
        threadpool_limits(1)
        self.model = model
        self.backend = backend
        self._zeros = np.zeros((1, len(model.classes)), np.float32)
        if model.arch == 'stgcn':
            if backend != 'torch':
                raise ValueError('an ST-GCN model (arch stgcn) runs on the torch backend only; '
                                 'vision_node runs graph-network models (arch gn) only')
            from avar_ros.core.vision.stgcn import TorchSTGCN
            self._network = TorchSTGCN(model)
        elif backend == 'numpy':
            from avar_ros.core.vision.numpy_model import NumpyGraphNetwork
            self._network = NumpyGraphNetwork(model.config, len(model.classes), model.weights)
        else:
            from avar_ros.core.vision.torch_backend import TorchNetwork
            self._network = TorchNetwork(model)

    @classmethod
    def load(cls, path, backend: str = 'numpy') -> 'VisionClassifier':
        """Load a model file (see `model_file.load_model`) and build the backend."""
        model = load_model(path)
        try:
            return cls(model, backend)
        except ValueError as err:
            raise ValueError(f'vision model {path}: {err}') from None

    @property
    def classes(self):
        """Class labels of the model."""
        return self.model.classes

    def logits(self, features: np.ndarray) -> np.ndarray:
        """Return (B, C) logits of the last message-passing step for (B, N, 9) features."""
        zeros = np.broadcast_to(self._zeros, (len(features), self._zeros.shape[1]))
        if self.model.arch == 'stgcn':
            return np.asarray(self._network(features, zeros)[-1])
        last = self._network.latent_globals(features, zeros)[-1]  # the other steps not decoded
        return self.logits_from_embeddings(last)

    def embeddings(self, windows: Sequence[tuple]) -> np.ndarray:
        """Return the (B, D) float32 embeddings of (stamps, joints) windows.

        The embedding is the global latent the decoder reads after the last message-passing step,
        so `logits_from_embeddings(embeddings(w))` equals the logits of `probabilities(w)`.
        """
        features = window_features(self.model, windows)
        zeros = np.broadcast_to(self._zeros, (len(features), self._zeros.shape[1]))
        return np.asarray(self._network.latent_globals(features, zeros)[-1], np.float32)

    def logits_from_embeddings(self, embeddings: np.ndarray) -> np.ndarray:
        """Return the (B, C) logits the decoder (head) gives for (B, D) embeddings."""
        return np.asarray(self._network.decode(np.asarray(embeddings, np.float32)))

    def probabilities(self, windows: Sequence[tuple]) -> np.ndarray:
        """Return (B, C) class probabilities of (stamps, joints) windows."""
        return softmax(self.logits(window_features(self.model, windows)))

    def predict(self, stamps: np.ndarray, joints: np.ndarray,
                reject_threshold: float = 0.0) -> Prediction:
        """Classify one window; answer 'unknown' when the best probability < reject_threshold."""
        p = self.probabilities([(stamps, joints)])[0]
        return Prediction.from_probabilities(self.model.classes, p, reject_threshold)
