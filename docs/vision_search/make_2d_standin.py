"""SYNTHETIC stand-in for small real 2D sets: generator clips projected to pixels, 5 fps, 3 s clips,
6 clips per class for training; 'later' clips of other performers for evaluation."""
import sys
import numpy as np
from avar_ros.core.activities import load_activities
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.data.synthetic import generate_clip

def to_2d(clip):
    frames = []
    for f in clip.frames:
        f = f.copy()
        z = np.maximum(f[..., 2:3], 0.1)
        f[..., :2] = np.where(f[..., 3:] > 0, 600 * f[..., :2] / z + [320, 240], 0)
        f[..., 2] = 0
        frames.append(f)
    return SkeletonSequence(clip.stamps, frames, False, clip.person_ids, clip.labels, source='synthetic 2D projection')

labels = [a.label for a in load_activities()]
for name, seed, n in (('train', 11, 6), ('later', 12, 10)):
    rng = np.random.default_rng(seed)
    clips = [to_2d(generate_clip(l, int(rng.integers(2**31)), fps=5.0, duration=3.0)) for l in labels for _ in range(n)]
    write_dataset(f'runs/data/real2d_{name}', clips, classes=labels)
print('ok')
