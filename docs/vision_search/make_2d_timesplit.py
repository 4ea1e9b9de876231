"""SYNTHETIC stand-in for the held-back real 2D set, evaluated on the later part of each clip.

Generator clips of 14 motion types (the 7 kitchen classes and 7 non-kitchen motions) are
recorded at 5, 10, 15 or 30 fps, stamped at 5 fps as `avar data convert --fps 5` does, projected
to pixels (y down, z = 0, undetected joints all zeros) by a camera drawn per clip, 3 clips per
type of 40-90 frames. Each clip is split in time: the first 60 % of its frames go to
runs/data/ts2d_train, the rest to runs/data/ts2d_later (same people and cameras, later frames).

    python docs/vision_search/make_2d_timesplit.py [seed]
"""
import sys

import numpy as np

from avar_ros.core.activities import load_activities
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.data.synthetic import generate_clip

OTHERS = ('idle', 'wave', 'drink', 'crouch', 'point', 'stretch', 'phone')
TRAIN_FRACTION = 0.6


def to_pixels(clip, rng):
    """Pinhole projection with a camera drawn per clip; stamps at 5 fps."""
    focal, cx, cy = rng.uniform(500, 1000), rng.uniform(280, 360), rng.uniform(200, 280)
    frames = []
    for frame in clip.frames:
        frame = np.asarray(frame, np.float32).copy()
        seen = frame[..., 3:] > 0
        z = np.maximum(frame[..., 2:3], 0.1)
        frame[..., :2] = np.where(seen, focal * frame[..., :2] / z + [cx, cy], 0.0)
        frame[..., 2] = 0.0
        frames.append(frame)
    stamps = np.arange(len(frames)) / 5.0
    return SkeletonSequence(stamps, frames, False, clip.person_ids, clip.labels,
                            source='synthetic 2D projection at 5 fps stamps')


def main(seed: int = 21) -> None:
    """Write the early and later parts of every clip as two datasets."""
    rng = np.random.default_rng(seed)
    labels = [a.label for a in load_activities()] + list(OTHERS)
    early, later = [], []
    for label in labels:
        for _ in range(3):
            fps, frames = float(rng.choice([5, 10, 15, 30])), int(rng.integers(40, 91))
            clip = to_pixels(generate_clip(label, int(rng.integers(2 ** 31)), fps=fps,
                                           duration=frames / fps), rng)
            cut = int(TRAIN_FRACTION * len(clip))
            for part, keep in ((early, slice(0, cut)), (later, slice(cut, None))):
                part.append(SkeletonSequence(clip.stamps[keep], clip.frames[keep], False,
                                             clip.person_ids[keep], clip.labels[keep],
                                             source=clip.source))
    write_dataset('runs/data/ts2d_train', early, classes=labels)
    write_dataset('runs/data/ts2d_later', later, classes=labels)
    print(f'{len(early)} clips of {len(labels)} types in runs/data/ts2d_train and ts2d_later')


if __name__ == '__main__':
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 21)
