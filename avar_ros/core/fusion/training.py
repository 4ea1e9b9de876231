"""Training of the fusion weights (torch) and fitting of the audio temperature (numpy).

The audio temperature T turns the audio model's cosine similarities s (C,) into
p_a = softmax(s / T).
It is fitted by minimising the audio NLL of the class each line NAMES (right and wrong lines alike;
neutral lines name none and are left out): that calibrates the audio model at its own task, and the
fusion weights then learn how far speech is to be trusted against vision.
"""
from typing import Dict, List, Sequence, Tuple

import numpy as np
import torch

from avar_ros.core.fusion.model import FusionModel, softmax


def audio_nll(similarities: np.ndarray, named: np.ndarray, temperature: float) -> float:
    """Return the mean negative log-likelihood of the named classes under softmax(s / T).

    Args:
        similarities: (N, C) cosine similarities.
        named: (N,) index of the class each line names.
        temperature: T > 0.
    """
    z = np.asarray(similarities, dtype=np.float64) / temperature
    z = z - z.max(axis=1, keepdims=True)
    log_p = z - np.log(np.exp(z).sum(axis=1, keepdims=True))
    return float(-log_p[np.arange(len(named)), named].mean())


def fit_temperature(similarities: np.ndarray, named: np.ndarray,
                    low: float = 1e-3, high: float = 10.0) -> float:
    """Return the T in [low, high] that minimises `audio_nll` (log grid, then a finer grid).

    Raises:
        ValueError: no samples.
    """
    if len(named) == 0:
        raise ValueError('fitting the audio temperature needs at least one line naming a class')
    grid = np.geomspace(low, high, 200)
    for _ in range(2):
        losses = [audio_nll(similarities, named, t) for t in grid]
        best = int(np.argmin(losses))
        grid = np.geomspace(grid[max(best - 1, 0)], grid[min(best + 1, len(grid) - 1)], 50)
    return float(grid[np.argmin([audio_nll(similarities, named, t) for t in grid])])


def audio_probabilities(similarities: np.ndarray, has_speech: np.ndarray,
                        temperature: float) -> np.ndarray:
    """Return p_a (N, C): softmax(s / T) where speech counts, zeros where none (or rejected)."""
    return softmax(np.asarray(similarities) / temperature) * np.asarray(has_speech)[:, None]


def train_fusion(labels: Sequence[str], p_vision: np.ndarray, p_audio: np.ndarray, y: np.ndarray,
                 audio_temperature: float, epochs: int = 100, lr: float = 1e-3,
                 batch_size: int = 32, seed: int = 0) -> Tuple[FusionModel, List[float]]:
    """Train w_a, w_v (initialised to ones) with cross-entropy and Adam on aligned samples.

    Args:
        p_vision: (N, C) vision probabilities.
        p_audio: (N, C) audio probabilities, rows of zeros for samples without speech.
        y: (N,) true class indices.

    Returns:
        The trained model and the mean training loss of every epoch.
    """
    generator = torch.Generator().manual_seed(seed)
    pv = torch.as_tensor(np.asarray(p_vision), dtype=torch.float32)
    pa = torch.as_tensor(np.asarray(p_audio), dtype=torch.float32)
    target = torch.as_tensor(np.asarray(y), dtype=torch.long)
    w_audio = torch.ones(len(labels), requires_grad=True)
    w_vision = torch.ones(len(labels), requires_grad=True)
    optimiser = torch.optim.Adam([w_audio, w_vision], lr=lr)
    history = []
    for _ in range(epochs):
        order = torch.randperm(len(target), generator=generator)
        total = 0.0
        for batch in order.split(batch_size):
            logits = w_audio * pa[batch] + w_vision * pv[batch]
            loss = torch.nn.functional.cross_entropy(logits, target[batch])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += float(loss.detach()) * len(batch)
        history.append(total / len(target))
    model = FusionModel(labels, w_audio.detach().double().numpy(),
                        w_vision.detach().double().numpy(), audio_temperature,
                        info={'trained': True, 'epochs': epochs, 'lr': lr,
                              'batch_size': batch_size, 'samples': int(len(target))})
    return model, history


def evaluate(y: np.ndarray, probabilities: np.ndarray, labels: Sequence[str]) -> Dict:
    """Return accuracy, per-class recall and the confusion matrix (rows = truth) of argmax answers.

    Args:
        y: (N,) true class indices.
        probabilities: (N, C); rows of zeros (no answer) count as wrong.
        labels: the C class names.
    """
    y = np.asarray(y)
    p = np.asarray(probabilities)
    answered = p.sum(axis=1) > 0
    guess = np.where(answered, p.argmax(axis=1), -1)
    confusion = np.zeros((len(labels), len(labels)), dtype=int)
    for t, g in zip(y[answered], guess[answered]):
        confusion[t, g] += 1
    support = np.bincount(y, minlength=len(labels))
    recall = np.diag(confusion) / np.maximum(support, 1)
    return {'accuracy': float(np.mean(guess == y)) if len(y) else float('nan'),
            'per_class': {label: float(r) for label, r in zip(labels, recall)},
            'support': {label: int(s) for label, s in zip(labels, support)},
            'confusion': confusion.tolist()}
