"""Training of the fusion weights and the audio temperature (torch), and their evaluation.

The audio temperature T turns the audio model's cosine similarities s (C,) into
p_a = softmax(s / T). It is learnt together with w_a and w_v by minimising the FUSED cross-entropy
against the true activity. (Minimising the audio NLL of the class a line names instead degenerates
here: the audio model's best class is nearly always the named one, so that NLL falls towards T -> 0
and p_a becomes one-hot, losing how sure the audio model was.) The recogniser's confidence c of
each transcript weighs p_a as the audio node does (`weigh_by_confidence`), in training too.
"""
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import torch

from avar_ros.core.audio.classifier import weigh_by_confidence
from avar_ros.core.fusion.model import DEFAULT_AUDIO_TEMPERATURE, FusionModel, softmax

# Chosen on the validation samples of the default models (docs/fusion.md): the smallest of
# 0.01, 0.1, 1, 10 at which speech alone names every class against a uniform vision answer;
# validation NLL 0.049 (0.048 without shrinkage).
DEFAULT_SHRINKAGE = 0.01


def audio_probabilities(similarities: np.ndarray, has_speech: np.ndarray, temperature: float,
                        confidence: Optional[np.ndarray] = None) -> np.ndarray:
    """Return p_a (N, C): softmax(s / T) weighed by the confidence where speech counts, else 0."""
    p = softmax(np.asarray(similarities) / temperature)
    if confidence is not None:
        p = weigh_by_confidence(p, np.asarray(confidence, dtype=np.float64)[:, None])
    return p * np.asarray(has_speech)[:, None]


def train_fusion(labels: Sequence[str], p_vision: np.ndarray, similarities: np.ndarray,
                 has_speech: np.ndarray, y: np.ndarray,
                 audio_temperature: float = DEFAULT_AUDIO_TEMPERATURE,
                 fit_temperature: bool = True, epochs: int = 100, lr: float = 1e-3,
                 batch_size: int = 32, seed: int = 0,
                 confidence: Optional[np.ndarray] = None,
                 shrinkage: float = DEFAULT_SHRINKAGE) -> Tuple[FusionModel, List[float]]:
    """Train w_a, w_v (initialised to ones) and log T with cross-entropy and Adam.

    Each weight is exp(shared + per-class deviation), so it stays positive (evidence for a
    class never counts against it), and `shrinkage` x the mean squared deviations pulls the
    per-class weights toward one weight per source. Without it, a class that vision never
    misses on the training samples gets an audio weight of about 0, and speech alone could
    then never name that class (when vision is unsure or answers `unknown`).

    Args:
        labels: the C class names.
        p_vision: (N, C) vision probabilities.
        similarities: (N, C) audio cosine similarities.
        has_speech: (N,) bool, False where no audio answer reaches the fusion (p_a = 0).
        y: (N,) true class indices.
        audio_temperature: T to start from (or to keep, without `fit_temperature`).
        fit_temperature: learn T together with the weights.
        epochs, lr, batch_size, seed: of the Adam mini-batch loop.
        confidence: (N,) recogniser confidence of each transcript (None: all 1).
        shrinkage: strength of the pull toward one weight per source (0: none).

    Returns:
        The trained model and the mean training loss of every epoch.
    """
    generator = torch.Generator().manual_seed(seed)
    pv = torch.as_tensor(np.asarray(p_vision), dtype=torch.float32)
    sims = torch.as_tensor(np.asarray(similarities), dtype=torch.float32)
    mask = torch.as_tensor(np.asarray(has_speech), dtype=torch.float32)[:, None]
    heard = torch.ones(len(mask), 1) if confidence is None else torch.as_tensor(
        np.asarray(confidence), dtype=torch.float32)[:, None]
    target = torch.as_tensor(np.asarray(y), dtype=torch.long)
    shared = torch.zeros(2, 1, requires_grad=True)
    deviation = torch.zeros(2, len(labels), requires_grad=True)
    log_t = torch.tensor(float(np.log(audio_temperature)), requires_grad=fit_temperature)
    optimiser = torch.optim.Adam([shared, deviation] + ([log_t] if fit_temperature else []),
                                 lr=lr)
    history = []
    for _ in range(epochs):
        order = torch.randperm(len(target), generator=generator)
        total = 0.0
        for batch in order.split(batch_size):
            p_audio = weigh_by_confidence(torch.softmax(sims[batch] / log_t.exp(), dim=1),
                                          heard[batch]) * mask[batch]
            w_audio, w_vision = (shared + deviation).exp()
            logits = w_audio * p_audio + w_vision * pv[batch]
            loss = (torch.nn.functional.cross_entropy(logits, target[batch])
                    + shrinkage * deviation.pow(2).mean())
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += float(loss.detach()) * len(batch)
        history.append(total / len(target))
    w_audio, w_vision = (shared + deviation).detach().exp().double().numpy()
    model = FusionModel(labels, w_audio, w_vision, float(log_t.detach().exp()),
                        info={'trained': True, 'epochs': epochs, 'lr': lr,
                              'batch_size': batch_size, 'samples': int(len(target)),
                              'shrinkage': shrinkage,
                              'temperature': 'fitted with the weights (fused NLL)'
                              if fit_temperature else 'fixed'})
    return model, history


def evaluate(y: np.ndarray, probabilities: np.ndarray, labels: Sequence[str]) -> Dict:
    """Return accuracy, per-class recall, NLL and the confusion matrix (rows = truth).

    `nll` is the mean -log p(true class) over the answered rows (the calibration of confidences).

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
    true_p = p[answered, y[answered]] if answered.any() else np.ones(1)
    return {'accuracy': float(np.mean(guess == y)) if len(y) else float('nan'),
            'nll': float(-np.log(np.maximum(true_p, 1e-12)).mean()),
            'per_class': {label: float(r) for label, r in zip(labels, recall)},
            'support': {label: int(s) for label, s in zip(labels, support)},
            'confusion': confusion.tolist()}
