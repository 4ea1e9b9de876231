"""Shared helpers of the vision tests: randomly initialised models with non-trivial statistics."""
import numpy as np
import torch

from avar_ros.core.vision.config import resolve_config
from avar_ros.core.vision.graph_network import build_network
from avar_ros.core.vision.model_file import VisionModel
from avar_ros.core.vision.torch_backend import network_arrays

CLASSES = ['sweep', 'wipe', 'cut', 'stir', 'roll', 'mix', 'peel']


def random_network(conf: str, seed: int = 0, n_frames: int = 10, **overrides):
    """A network whose BatchNorm running statistics were moved by a few training-mode passes."""
    torch.manual_seed(seed)
    config = resolve_config(conf, overrides)
    network = build_network(config, len(CLASSES))
    with torch.no_grad():
        for _ in range(3):
            network(torch.randn(8, 25 * n_frames, 9) * 2 + 0.5, torch.zeros(8, len(CLASSES)))
    network.eval()
    return config, network


def random_model(conf: str = 'conf1', seed: int = 0, n_frames: int = 10) -> VisionModel:
    """A VisionModel of random weights (not trained)."""
    config, network = random_network(conf, seed, n_frames)
    return VisionModel(
        config=config, classes=list(CLASSES), n_frames=n_frames, window_duration=2.0, hop=2.0,
        is_3d=True, feature_mean=np.linspace(-1, 1, 9).astype(np.float32),
        feature_std=np.linspace(0.5, 2, 9).astype(np.float32), weights=network_arrays(network),
        info={'seed': seed, 'data': 'none (random weights)'})


def linear_stream(fps: float, seconds: float, speed=(1.0, 0.5, 0.0)):
    """Synthetic skeleton whose joints all move at `speed` units/s from x = joint index."""
    stamps = np.arange(0.0, seconds + 1e-9, 1.0 / fps)
    joints = np.zeros((len(stamps), 25, 4), np.float32)
    joints[..., 0] = np.arange(25)
    joints[..., :3] += stamps[:, None, None] * np.asarray(speed)
    joints[..., 3] = 0.9
    return stamps, joints


def training_windows(classes, clips_per_class: int, duration: float, seed_step: int):
    """SYNTHETIC clips of `classes`, refined and windowed as for training (10 steps, 2 s)."""
    from avar_ros.core.data.synthetic import generate_clip
    from avar_ros.core.vision.train import clip_windows, speed_variants, TrainOptions
    clips = [generate_clip(label, seed=seed_step * i + k, duration=duration)
             for i in range(clips_per_class) for k, label in enumerate(classes)]
    options = TrainOptions(n_frames=10, window_duration=2.0, train_hop=0.5, min_frames=8)
    return clip_windows(clips, classes, options, speed_variants(options))
