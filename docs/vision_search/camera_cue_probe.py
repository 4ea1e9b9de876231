"""How much the camera frame adds on a later-part test: a random forest with and without it.

A random forest on window summaries (`baselines.summary_features`, body frame) is trained on every
window of the training clips (early and later part of the time split, recorded speed), three
ways: alone; with 5 camera-frame numbers per window appended (the mean and the standard deviation
over the window of the image position of the detected joints' mean, and their mean distance from
it: the apparent size); and with 6 numbers of the body's own motion, which do not depend on where
it stands (the RMS velocity, |net displacement| and standard deviation of the joints' mean, x and
y, in torso lengths, per second). Three forest seeds each; prints the accuracy on every window of
LATER.

    python docs/vision_search/camera_cue_probe.py TRAIN LATER
"""
import sys
from dataclasses import replace

import numpy as np

from avar_ros.core.data.dataset import load_dataset, read_manifest
from avar_ros.core.skeleton.body25 import JOINT_INDEX
from avar_ros.core.vision.baselines import summary_features
from avar_ros.core.vision.features import stamp_seconds
from avar_ros.core.vision.train import (class_list, clip_windows, dataset_windows, derive_timing,
                                        TrainOptions)

NECK, MID_HIP = JOINT_INDEX['Neck'], JOINT_INDEX['MidHip']


def camera_numbers(data) -> np.ndarray:
    """Return (W, 5): mean and std of the detected joints' mean position, and their spread."""
    joints = data.joints
    seen = joints[..., 3] > 0
    centre = (joints[..., :2] * seen[..., None]).sum(2) / np.maximum(seen.sum(2), 1)[..., None]
    spread = np.linalg.norm(joints[..., :2] - centre[:, :, None], axis=-1)
    size = (spread * seen).sum((1, 2)) / np.maximum(seen.sum((1, 2)), 1)
    return np.concatenate([centre.mean(1), centre.std(1), size[:, None]], 1)


def body_motion(data) -> np.ndarray:
    """Return (W, 6): RMS velocity, |net displacement| and std of the joints' mean, x and y."""
    joints = data.joints
    seen = joints[..., 3] > 0
    centre = (joints[..., :2] * seen[..., None]).sum(2) / np.maximum(seen.sum(2), 1)[..., None]
    both = seen[..., NECK] & seen[..., MID_HIP]
    torso = np.linalg.norm(joints[..., NECK, :2] - joints[..., MID_HIP, :2], axis=-1)
    size = (torso * both).sum(1) / np.maximum(both.sum(1), 1)
    size = np.where(size > 0, size, 1.0)[:, None]
    seconds = np.stack([stamp_seconds(s) for s in data.stamps])
    velocity = np.diff(centre, axis=1) / np.maximum(np.diff(seconds, axis=1), 1e-3)[..., None]
    rms = np.sqrt((velocity ** 2).mean(1)) / size
    net = np.abs(centre[:, -1] - centre[:, 0]) / size
    return np.concatenate([rms, net, centre.std(1) / size], 1)


def main(train_dir: str, later_dir: str) -> None:
    """Print the random forest's LATER accuracy alone, with the camera cue, with body motion."""
    from sklearn.ensemble import RandomForestClassifier
    sequences = load_dataset(train_dir)
    classes = class_list([e['label'] for e in read_manifest(train_dir)['files']])
    options = derive_timing(sequences, TrainOptions())
    data = dataset_windows(sequences, classes, options, (1.0,))
    later = clip_windows(load_dataset(later_dir), classes, replace(options, split='clips'))
    for name, extra in (('summaries', None), ('summaries + camera-frame centre and size',
                                              camera_numbers),
                        ('summaries + body motion', body_motion)):
        def x(windows, extra=extra):
            base = summary_features(windows.stamps, windows.joints, False)
            return np.concatenate([base, extra(windows)], 1) if extra else base
        scores = [np.mean(RandomForestClassifier(n_estimators=100, random_state=seed, n_jobs=1)
                          .fit(x(data), data.labels).predict(x(later)) == later.labels)
                  for seed in range(3)]
        print(f'{train_dir}: random forest on {name}: later {np.mean(scores):.1%} '
              f'(seeds 0-2: {", ".join(f"{s:.1%}" for s in scores)}) of {len(later.labels)}')


if __name__ == '__main__':
    main(*sys.argv[1:3])
