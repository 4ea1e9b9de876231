"""Train on a small 2D set split by time, evaluate its later part, beside three simple learners.

As `avar train vision --data TRAIN --out M.npz` then `avar evaluate vision --model M.npz --data
LATER --split all` do (same derived timing, same windows), plus on the same split:
- a per-frame logistic regression on the raw keypoints (x, y in pixels and confidence of the 25
  joints at each of a window's n_frames steps, camera frame, trained on every step of the training
  windows) with a window vote (summed log-probabilities), the reference the issue quotes;
- a logistic regression and a random forest on window summaries (`baselines.py`).
Prints one line per learner: validation (later 30 % of the training clips) and LATER accuracy.

    python docs/vision_search/small_real_probe.py TRAIN LATER [option=value ...] [--save M.npz]
    python docs/vision_search/small_real_probe.py TRAIN --inner [option=value ...]

--inner chooses without touching LATER: the early 70 % of each TRAIN clip is the training set
(split by time again inside), its later 30 % (the validation part of a plain run) plays LATER.

Options are `TrainOptions` fields (e.g. epochs=80 lr=1e-3 mirror=0.5).
"""
import json
import sys
import time
from dataclasses import fields, replace

import numpy as np

from avar_ros.core.data.dataset import load_dataset, read_manifest
from avar_ros.core.vision.baselines import (baseline_probabilities, fit_baselines,
                                            summary_features)
from avar_ros.core.vision.features import OVERSAMPLING
from avar_ros.core.vision.seeds import model_probabilities
from avar_ros.core.vision.train import (class_list, clip_windows, dataset_windows, derive_timing,
                                        speed_variants, time_parts, train,
                                        TrainOptions)


def raw_frames(data):
    """Return (W, n_frames, 75) x, y, confidence of every window step, camera frame."""
    steps = data.joints[:, ::OVERSAMPLING][..., [0, 1, 3]]
    return steps.reshape(steps.shape[0], steps.shape[1], -1)


def raw_keypoint_lr(train_part, sets, num_classes):
    """Per-frame logistic regression on raw keypoints, window vote: name -> accuracy."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    x = raw_frames(train_part)
    y = np.repeat(train_part.labels, x.shape[1])
    model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=3000)).fit(
        x.reshape(-1, x.shape[-1]), y)
    out = {}
    for name, data in sets.items():
        x = raw_frames(data)
        logp = np.log(np.clip(baseline_probabilities(
            model, x.reshape(-1, x.shape[-1]), num_classes), 1e-9, 1))
        votes = logp.reshape(len(data.labels), -1, num_classes).sum(1)
        out[name] = float(np.mean(votes.argmax(1) == data.labels))
    return out


def main(argv):
    """Train, evaluate, print one line per learner (and a JSON record)."""
    save = None
    if '--save' in argv:
        save = argv[argv.index('--save') + 1]
        argv = [a for a in argv if a not in ('--save', save)]
    inner = '--inner' in argv
    argv = [a for a in argv if a != '--inner']
    train_dir, later_dir, pairs = argv[0], None if inner else argv[1], argv[1 + (not inner):]
    names = {f.name for f in fields(TrainOptions)}
    overrides = {}
    for pair in pairs:
        key, value = pair.split('=')
        if key not in names:
            raise ValueError(f'unknown option {key}')
        constants = {'None': None, 'True': True, 'False': False}
        overrides[key] = (constants[value] if value in constants else value if value.isalpha()
                          else float(value) if '.' in value or 'e' in value else int(value))
    options = TrainOptions(**overrides)
    sequences = load_dataset(train_dir)
    if inner:
        sequences, later_sequences = zip(*(time_parts(s) for s in sequences))
    else:
        later_sequences = load_dataset(later_dir)
    classes = class_list([e['label'] for e in read_manifest(train_dir)['files']])
    options = derive_timing(sequences, options)
    data = dataset_windows(sequences, classes, options, speed_variants(options))
    later_opts = replace(options, split='clips')
    later = clip_windows(later_sequences, classes, later_opts)
    start = time.perf_counter()
    result = train(data, classes, options, progress=False)
    seconds = time.perf_counter() - start
    model = result.model
    if save:
        from avar_ros.core.vision.model_file import save_model
        save_model(save, model)
    recorded = data.speeds == 1.0
    refit = model.info['refit']
    parts = {'train': data.subset(data.split == 0), 'val': data.subset((data.split == 1)
                                                                       & recorded),
             'whole': data.subset(data.split <= int(refit))}
    record = {'options': overrides, 'window_duration': options.window_duration,
              'min_frames': options.min_frames, 'train_hop': options.train_hop,
              'windows': {k: int(len(v.labels)) for k, v in
                          (('train', parts['train']), ('val', parts['val']), ('later', later))},
              'refit': refit,
              'epochs_run': model.info['epochs_run'], 'best_epoch': model.info['best_epoch'] + 1,
              'seconds': round(seconds, 1)}
    accuracy = {'network': {'val': model.info['validation']['accuracy'], 'later': float(
        np.mean(model_probabilities(model, later).argmax(1) == later.labels))}}
    if result.before_refit is not None:
        accuracy['network before the refit'] = {'val': accuracy['network']['val'], 'later': float(
            np.mean(model_probabilities(result.before_refit, later).argmax(1) == later.labels))}
    # the baselines see what the network saw: training windows for val, + val for later (refit)
    fits = {'val': ('train', parts['val']), 'later': ('whole', later)}
    for key, (fit_on, windows) in fits.items():
        fitted = fit_baselines(summary_features(parts[fit_on].stamps, parts[fit_on].joints,
                                                False), parts[fit_on].labels, options.seed)
        x = summary_features(windows.stamps, windows.joints, False)
        for name, fit in fitted.items():
            accuracy.setdefault(f'{name} (summaries)', {})[key] = float(np.mean(
                baseline_probabilities(fit, x, len(classes)).argmax(1) == windows.labels))
        accuracy.setdefault('per-frame LR raw keypoints', {})[key] = raw_keypoint_lr(
            parts[fit_on], {key: windows}, len(classes))[key]
    record['accuracy'] = accuracy
    print(f"{train_dir}{' inner' if inner else ''} {overrides}: window "
          f"{options.window_duration} s, min_frames {options.min_frames}, windows "
          f"{record['windows']}, epochs {record['epochs_run']} "
          f"(best {record['best_epoch']}), {seconds:.0f} s")
    for name, acc in accuracy.items():
        print(f"  {name:>34}: val {acc['val']:.1%}  later {acc['later']:.1%}")
    print(json.dumps(record))


if __name__ == '__main__':
    main(sys.argv[1:])
