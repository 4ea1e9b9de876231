"""Feature check without the network: logistic regression on per-joint window statistics.

The same SYNTHETIC windows as `avar train vision` (speed 1, clip split with seed 0) and fresh
performers; statistics = mean, std and max |.| over time of each joint's 9 features. 'old' are
the features before issue 9's second pass (position, body velocity, joint velocity of the
low-passed window), 'new' those of `features.node_features`.

    avar data generate --out runs/data/syn100 --clips-per-class 100 --seed 0
    avar data generate --out runs/data/fresh999 --clips-per-class 40 --seed 999
    python docs/vision_search/feature_probe.py runs/data/syn100 runs/data/fresh999
"""
import sys

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from avar_ros.core.data.dataset import load_dataset, read_manifest
from avar_ros.core.vision import features as F
from avar_ros.core.vision.train import class_list, clip_windows, split_clips, TrainOptions


def windows(root):
    """Windows of a dataset with the default model's timing (1.97 s, 10 steps)."""
    classes = class_list([e['label'] for e in read_manifest(root)['files']])
    options = TrainOptions(window_duration=1.97, train_hop=0.492, min_frames=8, split='clips')
    return clip_windows(load_dataset(root), classes, options)


def old_features(stamps, fine):
    """Position, body velocity, joint velocity of the low-passed window (the old features)."""
    lowpass = F._lowpass_matrix(F.output_frames(fine.shape[1]))
    joints = (lowpass @ fine.reshape(len(fine), fine.shape[1], -1)).reshape(
        len(fine), len(lowpass), 25, 4)
    times = (lowpass @ stamps[..., None])[..., 0]
    positions, centre, present = F.body_frame(joints, True)
    body = np.broadcast_to(F.time_derivative(centre[..., None, :], times), positions.shape)
    velocity = F.time_derivative(positions, times) * present[..., None, :, None]
    return np.concatenate([positions, body, velocity], -1)


def new_features(stamps, fine):
    """`features.node_features` as (W, T, 25, 9)."""
    out = F.node_features(stamps, fine, True)
    return out.reshape(len(out), -1, 25, 9)


def statistics(f):
    """Mean, std and max |.| over time per joint and feature."""
    return np.concatenate([f.mean(1), f.std(1), np.abs(f).max(1)], -1).reshape(len(f), -1)


def main(train_root, fresh_root):
    """Print validation and fresh-performer accuracy of both feature sets."""
    train, fresh = windows(train_root), windows(fresh_root)
    split = split_clips(train.clip_labels, 0)[train.clips]
    for name, fn in (('old', old_features), ('new', new_features)):
        x = statistics(fn(train.stamps, train.joints))
        xf = statistics(fn(fresh.stamps, fresh.joints))
        model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000))
        model.fit(x[split == 0], train.labels[split == 0])
        val = model.score(x[split == 1], train.labels[split == 1])
        print(f'{name} features: validation {val:.1%}, fresh performers '
              f'{model.score(xf, fresh.labels):.1%}', flush=True)


if __name__ == '__main__':
    main(*sys.argv[1:3])
