"""Open set: an 'unknown' answer for what is none of the classes, and classes enrolled later.

Everything works on the vision model's embedding (the global latent its decoder reads,
`VisionClassifier.embeddings`) and its base logits. Per class a prototype (mean of unit-normalised
embeddings of its windows) with a radius (median cosine distance of the class's windows to it);
distances are in radii, so a tight class and a spread one are judged alike.

Scores (higher = more like a known class), chosen on validation data by `fit_open_set`:
- 'msp': maximum softmax probability after temperature scaling (T fitted by NLL);
- 'energy': T * logsumexp(logits / T);
- 'prototype': minus the distance (in radii) to the nearest prototype;
- 'combined': the sum of the 'msp' and 'prototype' scores, each standardised on known windows;
- 'mahalanobis': minus the Mahalanobis distance (shared covariance, per feature) of the window's
  embedding together with its summary (`window_summary`: per joint the mean and spread of the
  body-frame position the network reads, and the mean speed and acceleration) to the nearest
  class mean. It sees where the limbs are and how fast they move as well as what the network
  makes of it, so motions the network maps near a class (arms alone moving, as in the kitchen
  activities) still stand out.

Enrolled classes (no gradient training): class j gets a class mean (and a prototype) from its
examples, a second mean from their mirrored copies (the same activity done with the other hand;
its distance is that to the nearer of the two), and the logit
logsumexp(z) + gain * (d_base - d_j - offset_j), with d the squared Mahalanobis distance per
feature (a head without class means: the cosine distance to the prototypes in radii, gain
`sharpness`), d_base the distance to the nearest base class and z the base logits. The offset is
set at enrolment so that only ABSORBED of the known windows the head remembers (`memory`, a
sample of the calibration windows the base model names right) would switch to the new class
under this very rule (their base logits are remembered too).
The base logits and their ratios are untouched, so old classes keep their decisions except where
a window lies that much nearer the new class.
"""
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

SCORES = ('msp', 'energy', 'prototype', 'combined', 'mahalanobis')
# Scores `fit_open_set` chooses from: those that look at the embedding's geometry. Max softmax and
# energy read only the logits, which can be confident far from every training window (motion
# unlike the generator's); they are reported, and may be forced.
CHOSEN_FROM = ('prototype', 'combined', 'mahalanobis')
# Target share of known validation windows accepted by the fitted threshold: rejecting 1.5 % of
# known windows, most of them misclassified ones, keeps the known-accuracy drop within 2 points.
DEFAULT_TPR = 0.985
# Logit gain per radius of distance advantage of an enrolled prototype over the nearest base one.
DEFAULT_SHARPNESS = 4.0
# Weight, in example windows, of the median base radius in an enrolled class's radius.
RADIUS_PRIOR_WINDOWS = 5
# Share of the remembered, rightly named known windows an enrolled class may take over (sets
# its offset): within the 3-point budget of the old-class accuracy drop goal, with a margin for
# windows of people the calibration did not see.
ABSORBED = 0.02
MEMORY_PER_CLASS = 30  # calibration windows per class the head keeps (for enrolment offsets)
# Logit gain per unit of squared Mahalanobis distance per feature (enrolled classes): the
# distance decides, the base logits' uncertainty (logsumexp - max, at most log C) tips the balance
# only near the boundary. Heads written before it was stored used 1.
MAHALANOBIS_GAIN = 10.0
# Shrinkage of the shared covariance toward its mean variance (share of the trace per feature).
SHRINKAGE = 1e-2
POSITION_FEATURES = 3  # the first node features are the body-frame position (features.py)
# What `window_summary` holds: the posture alone (heads written before the motion summary), or
# the posture and the motion (per joint mean RMS velocity and acceleration).
SUMMARIES = ('posture', 'posture+motion')
DEFAULT_SUMMARY = 'posture+motion'


def _logsumexp(z: np.ndarray) -> np.ndarray:
    m = z.max(-1, keepdims=True)
    return (m + np.log(np.exp(z - m).sum(-1, keepdims=True)))[..., 0]


def _softmax(z: np.ndarray) -> np.ndarray:
    z = np.exp(z - z.max(-1, keepdims=True))
    return z / z.sum(-1, keepdims=True)


def window_summary(features: np.ndarray, kind: str = DEFAULT_SUMMARY,
                   joints: int = 25) -> np.ndarray:
    """Return (B, S) summaries of windows: posture, then motion (`kind` 'posture+motion').

    Posture: per joint the mean and std over frames of the position (2 * joints * 3 values).
    Motion: per joint the mean over frames of its RMS velocity and RMS acceleration per axis
    (joints * 6): how fast, how often and which way a limb moves, what tells mixing from
    stirring or peeling from cutting at the same place.

    Args:
        features: (B, frames * joints, 9) normalised node features: position, RMS velocity,
            RMS acceleration (features.py).
        kind: one of SUMMARIES.
        joints: joints per frame.
    """
    if kind not in SUMMARIES:
        raise ValueError(f'summary must be one of {list(SUMMARIES)}, got {kind!r}')
    f = np.asarray(features, np.float64)
    f = f.reshape(len(f), -1, joints, f.shape[-1])
    position = f[..., :POSITION_FEATURES]
    parts = [position.mean(1).reshape(len(f), -1), position.std(1).reshape(len(f), -1)]
    if kind == 'posture+motion':
        parts.append(f[..., POSITION_FEATURES:].mean(1).reshape(len(f), -1))
    return np.concatenate(parts, 1)


def shared_whitening(features: np.ndarray, labels: np.ndarray,
                     num_classes: int) -> Tuple[np.ndarray, np.ndarray]:
    """Return (C, F) class means and the (F, F) factor L of the shrunk shared precision.

    ||(x - mean) @ L||^2 / F is the squared Mahalanobis distance per feature.
    """
    x = np.asarray(features, np.float64)
    means = np.stack([x[labels == k].mean(0) for k in range(num_classes)])
    residual = x - means[labels]
    cov = residual.T @ residual / len(x)
    cov += SHRINKAGE * max(np.trace(cov) / len(cov), 1e-12) * np.eye(len(cov))
    return means, np.linalg.cholesky(np.linalg.inv(cov))


def unit(embeddings: np.ndarray) -> np.ndarray:
    """Return (B, D) embeddings scaled to unit length (zero rows stay zero)."""
    e = np.asarray(embeddings, np.float64)
    return e / np.maximum(np.linalg.norm(e, axis=-1, keepdims=True), 1e-12)


def prototype(embeddings: np.ndarray) -> np.ndarray:
    """Return the (D,) unit-length mean direction of (N, D) embeddings."""
    return unit(unit(embeddings).mean(0, keepdims=True))[0]


def class_prototypes(embeddings: np.ndarray, labels: np.ndarray,
                     num_classes: int) -> Tuple[np.ndarray, np.ndarray]:
    """Return (C, D) prototypes and (C,) radii (median cosine distance to the own prototype).

    Raises:
        ValueError: a class has no window.
    """
    labels = np.asarray(labels)
    missing = [k for k in range(num_classes) if not np.any(labels == k)]
    if missing:
        raise ValueError(f'no window of class index {missing} to build its prototype from')
    protos = np.stack([prototype(embeddings[labels == k]) for k in range(num_classes)])
    distance = 1.0 - np.sum(unit(embeddings) * protos[labels], -1)
    radii = np.array([max(np.median(distance[labels == k]), 1e-3) for k in range(num_classes)])
    return protos, radii


def fit_temperature(logits: np.ndarray, labels: np.ndarray) -> float:
    """Return the softmax temperature (0.05-20) that minimises the NLL of `labels`."""
    grid = np.exp(np.linspace(np.log(0.05), np.log(20.0), 121))
    z = np.asarray(logits, np.float64)
    nll = [np.mean(_logsumexp(z / t) - (z / t)[np.arange(len(z)), labels]) for t in grid]
    return float(grid[int(np.argmin(nll))])


def auroc(known: np.ndarray, unknown: np.ndarray) -> float:
    """Return the probability that a known window scores above an unknown one (ties count half)."""
    known, unknown = np.asarray(known, np.float64), np.asarray(unknown, np.float64)
    both = np.concatenate([known, unknown])
    order = np.argsort(both, kind='mergesort')
    ranks = np.empty(len(both))
    ranks[order] = np.arange(1, len(both) + 1)
    for value in np.unique(both):  # average ranks of ties
        tied = both == value
        ranks[tied] = ranks[tied].mean()
    return float((ranks[:len(known)].sum() - len(known) * (len(known) + 1) / 2)
                 / (len(known) * len(unknown)))


def fpr_at_tpr(known: np.ndarray, unknown: np.ndarray, tpr: float = 0.95) -> float:
    """Return the share of unknown windows accepted where `tpr` of the known ones are."""
    threshold = np.quantile(np.asarray(known, np.float64), 1.0 - tpr)
    return float(np.mean(np.asarray(unknown) >= threshold))


@dataclass
class Enrolled:
    """A class added from examples: its prototype and where the examples came from."""

    label: str
    verb: str
    synonyms: Tuple[str, ...]
    prototype: np.ndarray   # (D,) unit length
    radius: float           # cosine distance that counts as one radius (see `enrol`)
    offset: float           # radii the new prototype must be nearer than the base ones
    windows: int
    provenance: List[str]
    mean: Optional[np.ndarray] = None  # (F,) mean of the examples' Mahalanobis features
    mirror_mean: Optional[np.ndarray] = None  # (F,) that of their mirrored copies


@dataclass
class OpenSetHead:
    """Prototypes, score and threshold over a vision model's embedding; enrolled classes.

    Attributes:
        base_classes: the vision model's classes (order of its logits).
        prototypes, radii: (C, D) and (C,) of the base classes.
        temperature: softmax temperature of the 'msp' and 'energy' scores.
        score: one of SCORES.
        threshold: windows scoring below it are 'unknown'.
        standardise: score name -> (mean, std) on known windows (for 'combined').
        sharpness: logit gain per radius for enrolled classes.
        enrolled: classes added by `enrol`, in order.
        memory: (M, D) embeddings of known calibration windows (sets enrolment offsets).
        memory_summaries: (M, S) their `window_summary` (with class means).
        memory_correct: (M,) bool: the base model names the window's class (empty: all).
        memory_logits: (M, C) their base logits (empty: an older head, offsets from distances).
        mahalanobis_gain: logit gain per unit of Mahalanobis distance of enrolled classes.
        summary: the `window_summary` kind of the Mahalanobis features (one of SUMMARIES).
        means, whiten: (C, F) class means of the Mahalanobis features (embedding, then
            `window_summary`) and the (F, F) factor of their shared precision; empty: no
            'mahalanobis' score.
        fit: how the head was fitted (data, figures); free-form JSON.
    """

    base_classes: List[str]
    prototypes: np.ndarray
    radii: np.ndarray
    temperature: float = 1.0
    score: str = 'combined'
    threshold: float = float('-inf')
    standardise: Dict[str, Tuple[float, float]] = field(default_factory=dict)
    sharpness: float = DEFAULT_SHARPNESS
    enrolled: List[Enrolled] = field(default_factory=list)
    memory: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    fit: dict = field(default_factory=dict)
    means: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    whiten: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    memory_summaries: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    memory_correct: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    memory_logits: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    summary: str = DEFAULT_SUMMARY
    mahalanobis_gain: float = MAHALANOBIS_GAIN

    @property
    def labels(self) -> List[str]:
        """Every class: the base ones, then the enrolled ones."""
        return list(self.base_classes) + [e.label for e in self.enrolled]

    def distances(self, embeddings: np.ndarray) -> np.ndarray:
        """Return (B, C + K) cosine distances in radii to every prototype."""
        protos = [self.prototypes] + [e.prototype[None] for e in self.enrolled]
        radii = np.concatenate([self.radii, [e.radius for e in self.enrolled]])
        return (1.0 - unit(embeddings) @ np.concatenate(protos).T) / radii

    def mahalanobis(self, embeddings: np.ndarray, summaries: np.ndarray) -> np.ndarray:
        """Return (B, C + K) squared Mahalanobis distances per feature to every class mean.

        An enrolled class with a mirrored mean counts the nearer of its two means.
        """
        x = np.concatenate([np.asarray(embeddings, np.float64),
                            np.asarray(summaries, np.float64)], -1)
        means = np.concatenate([self.means] + [e.mean[None] for e in self.enrolled])
        white = (x[:, None] - means[None]) @ self.whiten
        d = (white * white).sum(-1) / len(self.whiten)
        c = len(self.base_classes)
        for j, e in enumerate(self.enrolled):
            if e.mirror_mean is not None:
                white = (x - e.mirror_mean) @ self.whiten
                d[:, c + j] = np.minimum(d[:, c + j], (white * white).sum(-1) / len(self.whiten))
        return d

    def enrolment_distances(self, embeddings: np.ndarray,
                            summaries: Optional[np.ndarray] = None) -> Tuple[np.ndarray, float]:
        """Return (B, C + K) distances that decide enrolled classes, and their logit gain.

        Raises:
            ValueError: the head has class means but no summaries are given.
        """
        if not len(self.means):
            return self.distances(embeddings), self.sharpness
        if summaries is None:
            raise ValueError('a head with class means needs the window summaries')
        return self.mahalanobis(embeddings, summaries), self.mahalanobis_gain

    def logits(self, base_logits: np.ndarray, embeddings: np.ndarray,
               summaries: Optional[np.ndarray] = None) -> np.ndarray:
        """Return (B, C + K) logits: the base logits, then one per enrolled class."""
        z = np.asarray(base_logits, np.float64)
        if not self.enrolled:
            return z
        d, gain = self.enrolment_distances(embeddings, summaries)
        c = len(self.base_classes)
        offsets = np.array([e.offset for e in self.enrolled])
        extra = _logsumexp(z)[:, None] + gain * (d[:, :c].min(1, keepdims=True)
                                                 - d[:, c:] - offsets)
        return np.concatenate([z, extra], -1)

    def raw_scores(self, logits: np.ndarray, embeddings: np.ndarray,
                   summaries: Optional[np.ndarray] = None) -> Dict[str, np.ndarray]:
        """Return every score but 'combined' for (B, C + K) logits and (B, D) embeddings.

        'mahalanobis' only with (B, S) `summaries` (`window_summary`) and a head that has means.
        """
        z = np.asarray(logits, np.float64) / self.temperature
        raw = {'msp': _softmax(z).max(-1), 'energy': self.temperature * _logsumexp(z),
               'prototype': -self.distances(embeddings).min(-1)}
        if summaries is not None and len(self.means):
            raw['mahalanobis'] = -self.mahalanobis(embeddings, summaries).min(-1)
        return raw

    def scores(self, logits: np.ndarray, embeddings: np.ndarray,
               summaries: Optional[np.ndarray] = None, name: Optional[str] = None):
        """Return the (B,) open-set score `name` (default: the head's); higher = more known.

        Raises:
            ValueError: an unknown score, or 'mahalanobis' without summaries or means.
        """
        name = name or self.score
        if name not in SCORES:
            raise ValueError(f'score must be one of {list(SCORES)}, got {name!r}')
        raw = self.raw_scores(logits, embeddings, summaries)
        if name == 'combined':
            return sum((raw[k] - self.standardise[k][0]) / self.standardise[k][1]
                       for k in ('msp', 'prototype'))
        if name not in raw:
            raise ValueError("the 'mahalanobis' score needs window summaries and class means")
        return raw[name]

    def accepted(self, logits: np.ndarray, embeddings: np.ndarray,
                 summaries: Optional[np.ndarray] = None) -> np.ndarray:
        """Return (B,) bool: the window scores at or above the fitted threshold."""
        return self.scores(logits, embeddings, summaries) >= self.threshold

    def to_json(self) -> dict:
        """Return the head as JSON-ready values (stored in the model file's `open_set`)."""
        return {
            'base_classes': list(self.base_classes), 'score': self.score, 'summary': self.summary,
            'mahalanobis_gain': float(self.mahalanobis_gain),
            'threshold': float(self.threshold), 'temperature': float(self.temperature),
            'sharpness': float(self.sharpness),
            'standardise': {k: [float(v) for v in mv] for k, mv in self.standardise.items()},
            'prototypes': np.round(self.prototypes, 6).tolist(),
            'radii': np.round(self.radii, 6).tolist(),
            'enrolled': [{'label': e.label, 'verb': e.verb, 'synonyms': list(e.synonyms),
                          'prototype': np.round(e.prototype, 6).tolist(),
                          'radius': float(e.radius), 'offset': float(e.offset),
                          'windows': e.windows, 'provenance': list(e.provenance),
                          **({} if e.mean is None else {'mean': np.round(e.mean, 6).tolist()}),
                          **({} if e.mirror_mean is None
                             else {'mirror_mean': np.round(e.mirror_mean, 6).tolist()})}
                         for e in self.enrolled],
            'memory': np.round(self.memory, 4).tolist(),
            'memory_summaries': np.round(self.memory_summaries, 4).tolist(),
            'memory_correct': [bool(v) for v in self.memory_correct],
            'memory_logits': np.round(self.memory_logits, 4).tolist(), 'fit': self.fit,
            'means': np.round(self.means, 6).tolist(),
            'whiten': np.round(self.whiten, 6).tolist()}

    @classmethod
    def from_json(cls, data: dict, classes: Sequence[str], dimension: int) -> 'OpenSetHead':
        """Read a head written by `to_json`, checked against the model's classes and embedding.

        Raises:
            ValueError: naming the first missing or inconsistent entry.
        """
        try:
            protos = np.asarray(data['prototypes'], np.float64)
            radii = np.asarray(data['radii'], np.float64)
            head = cls(list(data['base_classes']), protos, radii, float(data['temperature']),
                       str(data['score']), float(data['threshold']),
                       {k: (float(v[0]), float(v[1])) for k, v in data['standardise'].items()},
                       float(data['sharpness']), [],
                       np.asarray(data.get('memory', []), np.float64).reshape(-1, dimension),
                       dict(data.get('fit', {})))
            head.means = np.asarray(data.get('means', []), np.float64)
            head.whiten = np.asarray(data.get('whiten', []), np.float64)
            head.memory_summaries = np.asarray(data.get('memory_summaries', []), np.float64)
            head.memory_correct = np.asarray(data.get('memory_correct', []), bool)
            head.memory_logits = np.asarray(data.get('memory_logits', []), np.float64)
            head.summary = str(data.get('summary', 'posture'))  # older heads: posture only
            head.mahalanobis_gain = float(data.get('mahalanobis_gain', 1.0))
            head.enrolled = [Enrolled(str(e['label']), str(e['verb']),
                                      tuple(str(s) for s in e.get('synonyms', ())),
                                      np.asarray(e['prototype'], np.float64),
                                      float(e['radius']), float(e.get('offset', 0.0)),
                                      int(e['windows']),
                                      [str(p) for p in e.get('provenance', ())],
                                      None if 'mean' not in e
                                      else np.asarray(e['mean'], np.float64),
                                      None if 'mirror_mean' not in e
                                      else np.asarray(e['mirror_mean'], np.float64))
                             for e in data.get('enrolled', ())]
        except (KeyError, TypeError, ValueError, IndexError) as err:
            raise ValueError(f'open_set: malformed ({err!r})') from None
        if head.base_classes != list(classes):
            raise ValueError(f'open_set: base classes {head.base_classes} differ from the '
                             f'model classes {list(classes)}')
        if protos.shape != (len(classes), dimension) or radii.shape != (len(classes),):
            raise ValueError(f'open_set: prototypes {protos.shape} / radii {radii.shape} do not '
                             f'fit {len(classes)} classes of a {dimension}-d embedding')
        if any(e.prototype.shape != (dimension,) for e in head.enrolled):
            raise ValueError(f'open_set: an enrolled prototype is not {dimension}-d')
        if len(head.means):
            width = head.means.shape[-1]
            if (head.means.shape != (len(classes), width) or head.whiten.shape != (width, width)
                    or any(e.mean is None or e.mean.shape != (width,) for e in head.enrolled)
                    or any(e.mirror_mean is not None and e.mirror_mean.shape != (width,)
                           for e in head.enrolled)):
                raise ValueError(f'open_set: means {head.means.shape} / whiten '
                                 f'{head.whiten.shape} / enrolled means do not fit '
                                 f'{len(classes)} classes')
        if head.score not in SCORES or (head.score == 'combined' and not {
                'msp', 'prototype'} <= set(head.standardise)) or (
                head.score == 'mahalanobis' and not len(head.means)):
            raise ValueError(f'open_set: score {head.score!r} is unknown or lacks its '
                             'standardisation')
        if len(set(head.labels)) != len(head.labels):
            raise ValueError(f'open_set: labels repeat: {head.labels}')
        if (head.summary not in SUMMARIES
                or len(head.memory_correct) not in (0, len(head.memory))
                or len(head.memory_logits) not in (0, len(head.memory))):
            raise ValueError(f'open_set: summary {head.summary!r}, memory_correct or '
                             f'memory_logits ({len(head.memory_correct)}, '
                             f'{len(head.memory_logits)} of {len(head.memory)}) is wrong')
        return head


def fit_open_set(logits: np.ndarray, embeddings: np.ndarray, labels: np.ndarray,
                 classes: Sequence[str], prototype_mask: np.ndarray,
                 unknown_logits: Optional[np.ndarray] = None,
                 unknown_embeddings: Optional[np.ndarray] = None,
                 tpr: float = DEFAULT_TPR, score: Optional[str] = None,
                 summaries: Optional[np.ndarray] = None,
                 unknown_summaries: Optional[np.ndarray] = None,
                 summary: str = DEFAULT_SUMMARY) -> OpenSetHead:
    """Fit prototypes, class means, temperature, the score and its threshold on validation windows.

    Args:
        logits, embeddings, labels: (N, C), (N, D), (N,) known windows.
        classes: the model's classes.
        prototype_mask: (N,) bool: windows that build the prototypes and class means; the
            others fit temperature, standardisation and threshold.
        unknown_logits, unknown_embeddings: windows of motions that are none of the classes;
            when given (and `score` is None) the one of CHOSEN_FROM with the highest AUROC on
            them is chosen.
        tpr: share of known fitting windows the threshold accepts.
        score: force one of SCORES.
        summaries, unknown_summaries: (N, S) and (M, S) `window_summary` of the windows; without
            them the head has no 'mahalanobis' score.
        summary: the `window_summary` kind of `summaries`.

    Returns:
        The fitted head; `fit` records the AUROC of every score and the windows used.
    """
    prototype_mask = np.asarray(prototype_mask, bool)
    held = ~prototype_mask
    if not held.any():
        raise ValueError('no known window left to fit the threshold on (all build prototypes)')
    protos, radii = class_prototypes(embeddings[prototype_mask], labels[prototype_mask],
                                     len(classes))
    head = OpenSetHead(list(classes), protos, radii,
                       fit_temperature(logits[held], labels[held]), summary=summary)
    held_summaries = None if summaries is None else np.asarray(summaries)[held]
    if summaries is not None:
        head.means, head.whiten = shared_whitening(
            np.concatenate([embeddings, summaries], -1)[prototype_mask],
            labels[prototype_mask], len(classes))
    raw = head.raw_scores(logits[held], embeddings[held], held_summaries)
    head.standardise = {k: (float(v.mean()), float(max(v.std(), 1e-9))) for k, v in raw.items()}
    names = [k for k in SCORES if k != 'mahalanobis' or summaries is not None]
    known = {k: head.scores(logits[held], embeddings[held], held_summaries, k)
             for k in names}
    fit = {'known_windows': int(held.sum()), 'prototype_windows': int(prototype_mask.sum()),
           'tpr': tpr}
    if unknown_logits is not None and len(unknown_logits):
        unknown = {k: head.scores(unknown_logits, unknown_embeddings, unknown_summaries, k)
                   for k in names}
        fit['unknown_windows'] = int(len(unknown_logits))
        fit['auroc'] = {k: round(auroc(known[k], unknown[k]), 4) for k in names}
        score = score or max((k for k in CHOSEN_FROM if k in names),
                             key=lambda k: fit['auroc'][k])
    head.score = score or ('mahalanobis' if summaries is not None else 'combined')
    if head.score not in known:
        raise ValueError(f'score {head.score!r} cannot be fitted (mahalanobis needs summaries)')
    head.threshold = float(np.quantile(known[head.score], 1.0 - tpr))
    head.fit = fit
    rng = np.random.default_rng(0)
    keep = np.concatenate([rng.permutation(np.flatnonzero(held & (labels == k)))[
        :MEMORY_PER_CLASS] for k in range(len(classes))])
    keep = np.sort(keep)
    head.memory = np.asarray(embeddings, np.float64)[keep]
    head.memory_logits = np.asarray(logits, np.float64)[keep]
    head.memory_correct = head.memory_logits.argmax(1) == labels[keep]
    if summaries is not None:
        head.memory_summaries = np.asarray(summaries, np.float64)[keep]
    return head


def enrol(head: OpenSetHead, label: str, verb: str, embeddings: np.ndarray,
          provenance: Sequence[str], synonyms: Sequence[str] = (),
          min_windows: int = 1, summaries: Optional[np.ndarray] = None,
          mirrored: Optional[Tuple[np.ndarray, np.ndarray]] = None) -> OpenSetHead:
    """Return a copy of `head` with class `label` added from (N, D) example embeddings.

    With class means in the head, the examples' (N, S) `summaries` are needed: their mean of the
    Mahalanobis features becomes the class's (the shared covariance stays), and that of the
    (embeddings, summaries) of their `mirrored` copies, when given, its second mean.

    Its radius shrinks the examples' own estimate toward the typical class: (N * r_own +
    RADIUS_PRIOR_WINDOWS * r_base) / (N + RADIUS_PRIOR_WINDOWS), with r_own their median distance
    to their prototype times N / (N - 1) (the prototype was built from them) and r_base the median
    base radius. A single clip gives two or three windows, too few to trust their spread alone.
    Its offset is the (1 - ABSORBED) quantile, over the remembered known windows the base model
    names right (`memory_correct`: only they can lower the old-class accuracy), of the offset
    that would just let the new class win: how much nearer (in the distance of
    `enrolment_distances`) they lie to it than to every base class, plus (logsumexp(z) - max(z))
    / gain of their remembered base logits z (`memory_logits`). So at most ABSORBED of them
    switch under the rule of `OpenSetHead.logits`. A head without memory logits (older) uses the
    distances alone and an offset of at least 0.

    Raises:
        ValueError: empty or existing label, empty verb, fewer than `min_windows` examples,
        no summaries for a head with means.
    """
    label, verb = label.strip(), verb.strip()
    if not label:
        raise ValueError('label is empty')
    if label in head.labels or label == 'unknown':
        raise ValueError(f'label {label!r} already exists (classes: {head.labels})')
    if not verb:
        raise ValueError('verb is empty')
    if len(embeddings) < max(min_windows, 1):
        raise ValueError(f'{len(embeddings)} example windows, need at least {max(min_windows, 1)}')
    mean = mirror_mean = None
    if len(head.means):
        if summaries is None or len(summaries) != len(embeddings):
            raise ValueError('the head has class means: the examples need their summaries')
        mean = np.concatenate([embeddings, summaries], -1).mean(0)
        if mirrored is not None and len(mirrored[0]):
            mirror_mean = np.concatenate(mirrored, -1).mean(0)
    centre = prototype(embeddings)
    n = len(embeddings)
    own = np.median(1.0 - unit(embeddings) @ centre) * n / (n - 1) if n > 1 else 0.0
    typical = float(np.median(head.radii))
    radius = (n * own + RADIUS_PRIOR_WINDOWS * typical) / (n + RADIUS_PRIOR_WINDOWS)
    added = Enrolled(label, verb, tuple(s.strip() for s in synonyms if s.strip()), centre,
                     float(radius), 0.0, int(n), list(provenance), mean, mirror_mean)
    out = replace(head, enrolled=list(head.enrolled) + [added])
    with_means = bool(len(head.means))
    if len(head.memory) and (not with_means or len(head.memory_summaries) == len(head.memory)):
        d, gain = out.enrolment_distances(head.memory,
                                          head.memory_summaries if with_means else None)
        margin = d[:, :len(head.base_classes)].min(1) - d[:, -1]
        exact = len(head.memory_logits) == len(margin)
        if exact:
            z = head.memory_logits
            margin = margin + (_logsumexp(z) - z.max(1)) / gain
        if len(head.memory_correct) == len(margin) and head.memory_correct.any():
            margin = margin[head.memory_correct]
        offset = float(np.quantile(margin, 1.0 - ABSORBED))
        added.offset = offset if exact else max(offset, 0.0)
    return out


def open_set_metrics(known_scores: np.ndarray, known_correct: np.ndarray,
                     unknown_scores: np.ndarray, threshold: float) -> dict:
    """Return the open-set figures of one evaluation.

    Args:
        known_scores, known_correct: (N,) scores and whether the class answer is right, known
            windows.
        unknown_scores: (M,) scores of windows of motions that are none of the classes.
        threshold: windows scoring below it are rejected.

    Returns:
        auroc, fpr_at_95_tpr, unknown_rejected (share), known_rejected (share),
        known_accuracy_open (right and not rejected, of all known) and known_accuracy_closed.
    """
    known_scores = np.asarray(known_scores, np.float64)
    known_correct = np.asarray(known_correct, bool)
    accepted = known_scores >= threshold
    return {'auroc': auroc(known_scores, unknown_scores),
            'fpr_at_95_tpr': fpr_at_tpr(known_scores, unknown_scores, 0.95),
            'unknown_rejected': float(np.mean(np.asarray(unknown_scores) < threshold)),
            'known_rejected': float(np.mean(~accepted)),
            'known_accuracy_closed': float(np.mean(known_correct)),
            'known_accuracy_open': float(np.mean(known_correct & accepted)),
            'known_windows': int(len(known_scores)), 'unknown_windows': int(len(unknown_scores))}
