"""Seeds and intervals: one configuration trained with several seeds, beside the baselines.

Each seed is its own split draw (`train.split_clips`; a time split does not depend on the seed) and
its own initialisation, augmentation and batch order: `TrainOptions.seed` drives all of them.
Selection stays on validation (early stopping inside `train.train`); the test split of each seed
(the validation split where a time split has none) is evaluated once, per window and per clip
(majority vote of the clip's windows, ties broken by the summed probabilities). Intervals: per run
the Wilson score interval of its test accuracy (windows of one clip are not independent, so the
per-window one is too narrow); over the seeds mean +- t(0.975, n-1) * sd / sqrt(n).
"""
import copy
import time
from dataclasses import asdict
from pathlib import Path
from typing import Dict, Optional, Sequence

import numpy as np

from avar_ros.core.vision.baselines import (baseline_probabilities, fit_baselines,
                                            summary_features)
from avar_ros.core.vision.classifier import normalised_features, softmax, VisionClassifier
from avar_ros.core.vision.model_file import save_model, VisionModel
from avar_ros.core.vision.train import SPLITS, train, TrainOptions, WindowData

Z95 = 1.959963984540054   # two-sided 95 % normal quantile


def wilson_interval(correct: int, total: int, z: float = Z95):
    """Return the (low, high) Wilson score interval of a proportion correct / total."""
    if total == 0:
        return (float('nan'), float('nan'))
    p = correct / total
    centre = (p + z * z / (2 * total)) / (1 + z * z / total)
    half = z * np.sqrt(p * (1 - p) / total + z * z / (4 * total * total)) / (1 + z * z / total)
    return (float(centre - half), float(centre + half))


def t_interval(values: Sequence[float], level: float = 0.95):
    """Return (mean, half width) of the t interval of the mean; half width nan for one value."""
    from scipy.stats import t
    values = np.asarray(values, np.float64)
    if len(values) < 2:
        return float(values.mean()), float('nan')
    half = t.ppf(0.5 + level / 2, len(values) - 1) * values.std(ddof=1) / np.sqrt(len(values))
    return float(values.mean()), float(half)


def clip_votes(probabilities: np.ndarray, clips: np.ndarray):
    """Return (clip ids, predicted class per clip): the majority of its windows' argmax.

    Ties go to the tied class with the largest summed probability.
    """
    ids = np.unique(clips)
    predicted = probabilities.argmax(1)
    out = []
    for clip in ids:
        members = clips == clip
        votes = np.bincount(predicted[members], minlength=probabilities.shape[1])
        tied = votes == votes.max()
        out.append(int(np.argmax(np.where(tied, probabilities[members].sum(0), -np.inf))))
    return ids, np.asarray(out, np.int64)


def accuracy_record(probabilities: np.ndarray, labels: np.ndarray, clips: np.ndarray) -> dict:
    """Return window and clip accuracy with their counts and Wilson intervals."""
    correct = int(np.sum(probabilities.argmax(1) == labels))
    ids, voted = clip_votes(probabilities, clips)
    truth = np.array([np.bincount(labels[clips == c]).argmax() for c in ids])
    clip_correct = int(np.sum(voted == truth))
    return {'window': {'accuracy': correct / len(labels), 'correct': correct,
                       'total': int(len(labels)), 'wilson95': wilson_interval(correct,
                                                                              len(labels))},
            'clip': {'accuracy': clip_correct / len(ids), 'correct': clip_correct,
                     'total': int(len(ids)), 'wilson95': wilson_interval(clip_correct, len(ids))}}


def split_parts(data: WindowData, seed: int) -> Dict[str, WindowData]:
    """Return the train / val / test windows `train.train` uses for this seed.

    Training keeps every speed variant; validation and test only the recorded speed.
    """
    split = data.window_split(seed)
    recorded = data.speeds == 1.0
    return {name: data.subset((split == i) & (recorded | (i == 0)))
            for i, name in enumerate(SPLITS)}


def model_probabilities(model: VisionModel, data: WindowData, batch: int = 256) -> np.ndarray:
    """Return (W, C) probabilities of a model file's network (ST-GCN on torch, else numpy)."""
    classifier = VisionClassifier(model, 'torch' if model.arch == 'stgcn' else 'numpy')
    features = normalised_features(model, data.stamps, data.joints)
    return np.concatenate([softmax(classifier.logits(features[i:i + batch]))
                           for i in range(0, len(features), batch)])


def baseline_records(parts: Dict[str, WindowData], num_classes: int, seed: int,
                     others: Optional[Dict[str, WindowData]] = None,
                     held_out: str = 'test') -> dict:
    """Fit LR and RF on the training windows; return name -> {held_out: record, ...}.

    Args:
        parts: `split_parts` output.
        num_classes: number of classes.
        seed: the random forest's seed.
        others: more named window sets to evaluate on (every window), e.g. fresh performers.
        held_out: the split reported ('val' where a time split has no test split).
    """
    start = time.perf_counter()
    train_part = parts['train']
    fitted = fit_baselines(summary_features(train_part.stamps, train_part.joints,
                                            train_part.is_3d), train_part.labels, seed)
    seconds = time.perf_counter() - start
    sets = {held_out: parts[held_out], **(others or {})}
    out = {}
    for name, model in fitted.items():
        out[name] = {'fit_seconds_all_baselines': round(seconds, 1)}
        for key, windows in sets.items():
            x = summary_features(windows.stamps, windows.joints, windows.is_3d)
            out[name][key] = accuracy_record(baseline_probabilities(model, x, num_classes),
                                             windows.labels, windows.clips)
    return out


def baseline_report(data: WindowData, num_classes: int, seed: int,
                    held_out: str = 'test') -> str:
    """Return one line per baseline: its accuracy on the held-out split of `seed`."""
    lines = []
    for name, record in baseline_records(split_parts(data, seed), num_classes, seed, None,
                                         held_out).items():
        w, c = record[held_out]['window'], record[held_out]['clip']
        lines.append(f"{name} on the same {held_out} split (summary features): "
                     f"{w['accuracy']:.1%} of {w['total']} windows, {c['accuracy']:.1%} of "
                     f"{c['total']} clips")
    return '\n'.join(lines)


def _interval(values: Sequence[float]) -> dict:
    mean, half = t_interval(values)
    return {'mean': mean, 'half_width95': half, 'values': [float(v) for v in values]}


def _sets(run: dict):
    """Names of the window sets a run was evaluated on ('test', then the others)."""
    return [k for k in run if isinstance(run[k], dict) and 'window' in run[k]]


def summarise(runs: Sequence[dict], name: str) -> dict:
    """Return the intervals over the seeds: rows of model, window set, window and clip accuracy.

    Args:
        runs: per-seed records of `run_seeds`.
        name: what to call the trained network in the rows.
    """
    rows = []
    models = [(name, lambda r: r)] + [(b, lambda r, b=b: r['baselines'][b])
                                      for b in runs[0].get('baselines', {})]
    for key in _sets(runs[0]):
        for model, pick in models:
            rows.append({'model': model, 'on': key, **{
                level: _interval([pick(r)[key][level]['accuracy'] for r in runs])
                for level in ('window', 'clip')}})
    return {'rows': rows, 'training_seconds': _interval([r['training_seconds'] for r in runs])}


def run_seeds(data: WindowData, classes: Sequence[str], options: TrainOptions,
              seeds: Sequence[int], data_info: Optional[dict] = None,
              others: Optional[Dict[str, WindowData]] = None, save_dir=None,
              baselines: bool = True, progress: bool = False, log=print) -> dict:
    """Train `options` once per seed; return per-seed records and their intervals.

    Args:
        data: windows of every speed variant (`train.clip_windows`).
        classes: class labels.
        options: the configuration; its seed is replaced by each of `seeds`.
        seeds: at least one seed (three or more for an interval).
        data_info: recorded in each model file.
        others: more named window sets (every window) each model is evaluated on.
        save_dir: where each seed's model file `seed<k>.npz` goes; None = not saved.
        baselines: fit LR and RF on each seed's training split too.
        progress: tqdm bar per training.
        log: called with one line per finished seed.
    """
    runs = []
    for seed in seeds:
        opts = copy.copy(options)
        opts.seed = int(seed)
        result = train(data, classes, opts, data_info, progress)
        parts = split_parts(data, opts.seed)
        record = {'seed': opts.seed, 'training_seconds': result.seconds,
                  'epochs_run': result.model.info['epochs_run'],
                  'best_epoch': result.model.info['best_epoch'],
                  'val_window_accuracy': result.val_metrics['accuracy']}
        held = result.held_out
        sets = {held: parts[held], **(others or {})}
        for key, windows in sets.items():
            record[key] = accuracy_record(model_probabilities(result.model, windows),
                                          windows.labels, windows.clips)
        if baselines:
            record['baselines'] = baseline_records(parts, len(classes), opts.seed, others, held)
        if save_dir is not None:
            path = Path(save_dir) / f'seed{opts.seed}.npz'
            save_model(path, result.model)
            record['model'] = str(path)
        runs.append(record)
        log(one_line(record))
    name = f'graph network {options.conf}' if options.arch == 'gn' else 'ST-GCN'
    recorded = {k: v for k, v in asdict(options).items() if k != 'seed'}
    return {'model': name, 'arch': options.arch, 'options': recorded,
            'seeds': [int(s) for s in seeds],
            'classes': list(classes), 'data': data_info or {},
            'each_seed_draws': 'split, initialisation, augmentation, batch order',
            'runs': runs, 'intervals': summarise(runs, name)}


def combine(summaries: Sequence[dict]) -> dict:
    """Return one summary of the runs of several (same model, options and data; distinct seeds).

    Raises:
        ValueError: the summaries differ in model, classes or data, or repeat a seed.
    """
    first = summaries[0]
    for other in summaries[1:]:
        for key in ('model', 'options', 'classes', 'data', 'fresh_data'):
            if other.get(key) != first.get(key):
                raise ValueError(f'summaries differ in {key}: {first.get(key)!r} vs '
                                 f'{other.get(key)!r}')
    runs = sorted((r for s in summaries for r in s['runs']), key=lambda r: r['seed'])
    seeds = [r['seed'] for r in runs]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f'a seed appears twice: {seeds}')
    return {**first, 'seeds': seeds, 'runs': runs, 'intervals': summarise(runs, first['model'])}


def one_line(record: dict) -> str:
    """Return a one-line account of one seed's run."""
    parts = [f"seed {record['seed']}: val {record['val_window_accuracy']:.1%}"]
    for key in _sets(record):
        parts.append(f"{key} {record[key]['window']['accuracy']:.1%} of "
                     f"{record[key]['window']['total']} windows, "
                     f"{record[key]['clip']['accuracy']:.1%} of {record[key]['clip']['total']} "
                     'clips')
    for name, base in record.get('baselines', {}).items():
        parts.append(f"{name} test {base['test']['window']['accuracy']:.1%}")
    return '; '.join(parts) + f"; {record['training_seconds']:.0f} s"


def markdown(summary: dict) -> str:
    """Return the intervals over the seeds as a markdown table."""
    lines = [f"{summary['model']}, seeds {summary['seeds']} (each its own split draw and "
             'initialisation): mean +- 95 % t interval over the seeds', '',
             '| model | evaluated on | window accuracy | clip accuracy (majority vote) |',
             '|---|---|---|---|']
    for row in summary['intervals']['rows']:
        lines.append(f"| {row['model']} | {row['on']} | {_pm(row['window'])} | "
                     f"{_pm(row['clip'])} |")
    seconds = summary['intervals']['training_seconds']
    lines += ['', f"training time {_pm(seconds, '.0f')} s per seed (one thread, shared machine)"]
    return '\n'.join(lines)


def _pm(interval: dict, form: str = '.1%') -> str:
    half = interval['half_width95']
    mean = format(interval['mean'], form)
    return mean if np.isnan(half) else f'{mean} +- {format(half, form)}'
