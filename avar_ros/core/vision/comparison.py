"""The comparison table: vision models and the LR / RF baselines on the same windows.

Every model is evaluated on the same recordings, cut with its own timing: every window of a dataset
(e.g. freshly generated performers) and the windows of a session recording that lie wholly inside
one activity, cut as vision_node cuts them (hop = the model's hop). The baselines are fitted on the
training split of the first model's own training run (its data, timing and seed) and see its
windows. Speed: model only (features
precomputed), batch 1, one thread, every model in the same process, so ratios are comparable.
"""
import time
from typing import Dict, List, Sequence, Tuple

import numpy as np

from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.core.vision.baselines import (baseline_probabilities, BASELINES, fit_baselines,
                                            summary_features)
from avar_ros.core.vision.classifier import normalised_features, VisionClassifier
from avar_ros.core.vision.features import resample
from avar_ros.core.vision.model_file import VisionModel
from avar_ros.core.vision.seeds import accuracy_record, model_probabilities
from avar_ros.core.vision.train import WindowData
from avar_ros.core.vision.window import SlidingWindows

STATISTICS = ('running_mean', 'running_var')


def session_windows(sequence: SkeletonSequence, classes: Sequence[str], model: VisionModel,
                    min_frames: int, max_missing_fraction: float = 0.7) -> WindowData:
    """Return the windows of a session wholly inside one known activity, cut as the node does.

    Consecutive windows of one activity segment share a clip id (for the per-clip vote).
    """
    index = {c: i for i, c in enumerate(classes)}
    stamps, joints = PoseRefiner().refine_sequence(sequence)
    frame_labels = sequence.labels[np.searchsorted(seconds_to_ns(sequence.stamps), stamps)]
    cutter = SlidingWindows(model.window_duration, model.hop, min_frames, max_missing_fraction)
    out = {k: [] for k in ('stamps', 'joints', 'labels', 'clips')}
    segment, previous = -1, None
    for window in cutter.windows(stamps, joints):
        labels = set(frame_labels[np.isin(stamps, window.stamps)])
        if window.skip_reason or len(labels) != 1 or NO_LABEL in labels:
            previous = None
            continue
        label = labels.pop()
        if label not in index:
            previous = None
            continue
        segment += label != previous
        previous = label
        times, resampled = resample(window.seconds, window.joints, model.n_frames)
        for key, value in (('stamps', times), ('joints', resampled), ('labels', index[label]),
                           ('clips', segment)):
            out[key].append(value)
    if not out['labels']:
        raise ValueError('no window of the session lies wholly inside a known activity')
    clips = np.asarray(out['clips'])
    return WindowData(np.stack(out['stamps']), np.stack(out['joints']).astype(np.float32),
                      np.asarray(out['labels']), clips,
                      np.asarray([out['labels'][int(np.flatnonzero(clips == c)[0])]
                                  for c in range(segment + 1)]),
                      np.ones(len(clips)), sequence.is_3d)


def parameter_count(model: VisionModel) -> int:
    """Return the number of learnt parameters (BatchNorm running statistics not counted)."""
    return int(sum(v.size for k, v in model.weights.items() if not k.endswith(STATISTICS)))


def timed_ms(fn, inputs: List, warmup: int = 20) -> np.ndarray:
    """Return the milliseconds `fn(x)` takes for each x of `inputs`, after `warmup` calls."""
    for x in inputs[:warmup]:
        fn(x)
    times = []
    for x in inputs:
        start = time.perf_counter()
        fn(x)
        times.append(time.perf_counter() - start)
    return np.asarray(times) * 1e3


def compare(models: Dict[str, Tuple[VisionModel, Dict[str, WindowData]]],
            train_windows: WindowData, seed: int, timing_windows: int = 200) -> List[dict]:
    """Evaluate every model and both baselines on the same named window sets; time each.

    Args:
        models: name -> (model file, name -> its windows): the graph network or ST-GCN with the
            window sets cut and resampled with that model's timing. Every model has the same
            set names; the first model's windows also serve the baselines.
        train_windows: the baselines' training windows (the first model's training split).
        seed: the random forest's seed.
        timing_windows: windows of the first set timed per model, batch 1.
    """
    from threadpoolctl import threadpool_limits
    import torch
    threadpool_limits(1)
    torch.set_num_threads(1)
    rows = []
    for name, (model, sets) in models.items():
        classifier = VisionClassifier(model, 'torch' if model.arch == 'stgcn' else 'numpy')
        timing_set = next(iter(sets.values()))
        features = normalised_features(model, timing_set.stamps[:timing_windows],
                                       timing_set.joints[:timing_windows])
        rows.append({
            'model': name, 'arch': model.arch, 'parameters': parameter_count(model),
            'training_seconds': model.info.get('training_seconds'),
            'ms_per_window': float(np.median(timed_ms(
                classifier.logits, [features[i:i + 1] for i in range(len(features))], 10))),
            **{key: accuracy_record(model_probabilities(model, w), w.labels, w.clips)
               for key, w in sets.items()}})
    reference, sets = next(iter(models.values()))
    start = time.perf_counter()
    fitted = fit_baselines(summary_features(train_windows.stamps, train_windows.joints,
                                            train_windows.is_3d), train_windows.labels, seed)
    fit_seconds = time.perf_counter() - start
    timing_set = next(iter(sets.values()))
    x_time = summary_features(timing_set.stamps[:timing_windows],
                              timing_set.joints[:timing_windows], timing_set.is_3d)
    for name in BASELINES:
        base = fitted[name]
        rows.append({
            'model': name, 'arch': 'baseline', 'parameters': None,
            'training_seconds': round(fit_seconds, 1),
            'ms_per_window': float(np.median(timed_ms(
                base.predict_proba, [x_time[i:i + 1] for i in range(len(x_time))], 10))),
            **{key: accuracy_record(baseline_probabilities(
                base, summary_features(w.stamps, w.joints, w.is_3d), len(reference.classes)),
                w.labels, w.clips) for key, w in sets.items()}})
    return rows


def table(rows: Sequence[dict], sets: Sequence[str]) -> str:
    """Return the comparison rows in markdown: window accuracy with its Wilson 95 % interval."""
    head = ['model', 'parameters'] + [f'{s} (windows)' for s in sets] + [
        'ms per window', 'training s']
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for row in rows:
        cells = [row['model'], f"{row['parameters']:,}" if row['parameters'] else '-']
        for key in sets:
            w = row[key]['window']
            low, high = w['wilson95']
            cells.append(f"{w['accuracy']:.1%} [{low:.1%}, {high:.1%}] of {w['total']}")
        cells.append(f"{row['ms_per_window']:.2f}")
        seconds = row['training_seconds']
        cells.append('-' if seconds is None else f'{seconds:.0f}')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)
