"""How much the camera frame adds on a later-part test: a random forest with and without it.

A random forest on window summaries (`baselines.summary_features`, body frame) is trained on every
window of the training clips (early and later part of the time split, recorded speed), once alone
and once with 5 camera-frame numbers per window appended: the mean and the standard deviation over
the window of the image position of the detected joints' mean, and their mean distance from it
(the apparent size). Prints the accuracy on every window of LATER for both.

    python docs/vision_search/camera_cue_probe.py TRAIN LATER
"""
import sys
from dataclasses import replace

import numpy as np

from avar_ros.core.data.dataset import load_dataset, read_manifest
from avar_ros.core.vision.baselines import summary_features
from avar_ros.core.vision.train import (class_list, clip_windows, dataset_windows, derive_timing,
                                        TrainOptions)


def camera_numbers(data) -> np.ndarray:
    """Return (W, 5): mean and std of the detected joints' mean position, and their spread."""
    joints = data.joints
    seen = joints[..., 3] > 0
    centre = (joints[..., :2] * seen[..., None]).sum(2) / np.maximum(seen.sum(2), 1)[..., None]
    spread = np.linalg.norm(joints[..., :2] - centre[:, :, None], axis=-1)
    size = (spread * seen).sum((1, 2)) / np.maximum(seen.sum((1, 2)), 1)
    return np.concatenate([centre.mean(1), centre.std(1), size[:, None]], 1)


def main(train_dir: str, later_dir: str) -> None:
    """Print the random forest's LATER accuracy without and with the camera-frame numbers."""
    from sklearn.ensemble import RandomForestClassifier
    sequences = load_dataset(train_dir)
    classes = class_list([e['label'] for e in read_manifest(train_dir)['files']])
    options = derive_timing(sequences, TrainOptions())
    data = dataset_windows(sequences, classes, options, (1.0,))
    later = clip_windows(load_dataset(later_dir), classes, replace(options, split='clips'))
    for name, extra in (('summaries', False), ('summaries + camera-frame centre and size', True)):
        def x(windows, extra=extra):
            base = summary_features(windows.stamps, windows.joints, False)
            return np.concatenate([base, camera_numbers(windows)], 1) if extra else base
        forest = RandomForestClassifier(n_estimators=100, random_state=0, n_jobs=1)
        forest.fit(x(data), data.labels)
        print(f'{train_dir}: random forest on {name}: later '
              f'{np.mean(forest.predict(x(later)) == later.labels):.1%} of {len(later.labels)}')


if __name__ == '__main__':
    main(*sys.argv[1:3])
