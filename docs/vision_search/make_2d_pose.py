"""SYNTHETIC 2D stand-in whose classes differ in POSE (held arm positions and lean), not motion.

The held-back real set's classes differ in pose; the other stand-in's (make_2d_timesplit.py) in
fast motion. Here each of 12 classes is a posture held with the generator's hand unsteadiness,
body sway, sensor noise, dropped joints and ghosts (`synthetic._render`): the two wrists at
class-specific targets (hanging, at the hip, in front low or high, to the side, overhead), and a
lean. Two pairs are mirror images (right arm up / left arm up; right arm to the side / left arm to
the side), which mirroring augmentation would confuse. Projection to pixels, 5 fps stamps, 3 clips
per class of 40-90 frames, and the time split into runs/data/pose2d_train / pose2d_later as in
make_2d_timesplit.py. Also prints a per-frame logistic regression on the raw keypoints (x, y,
confidence; trained on every frame of pose2d_train) on the later frames, the reference the issue
quotes for the real set.

    python docs/vision_search/make_2d_pose.py [seed]
"""
import sys
from pathlib import Path

import numpy as np

from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.data.synthetic import _hold, _render, sample_performer, Tracks

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_2d_timesplit import to_pixels, TRAIN_FRACTION  # noqa: E402

# (right wrist, left wrist) in body-frame fractions of the height (right, up, forward), lean (rad)
SPOTS = {'hang': (0.12, 0.5, 0.04), 'hip': (0.2, 0.56, -0.04), 'low': (0.12, 0.58, 0.3),
         'high': (0.1, 0.78, 0.3), 'side': (0.45, 0.8, 0.0), 'up': (0.14, 1.12, 0.05)}
POSES = {
    'rest': ('hang', 'hang', 0.05), 'hands_on_hips': ('hip', 'hip', 0.05),
    'hold_low': ('low', 'low', 0.2), 'hold_high': ('high', 'high', 0.05),
    'right_up': ('up', 'hang', 0.05), 'left_up': ('hang', 'up', 0.05),
    'both_up': ('up', 'up', 0.05), 'right_side': ('side', 'hang', 0.05),
    'left_side': ('hang', 'side', 0.05), 't_pose': ('side', 'side', 0.05),
    'bow': ('low', 'low', 0.6), 'right_low_left_hip': ('low', 'hip', 0.1),
}


def pose_tracks(pose: str, t: np.ndarray, performer, rng) -> Tracks:
    """Return the tracks of one held posture (wrists, lean) for `performer`."""
    right_spot, left_spot, lean = POSES[pose]
    h = performer.height
    right = np.array(SPOTS[right_spot]) * h
    left = np.array(SPOTS[left_spot]) * (-h, h, h)
    right, left = (_hold(t, p * rng.uniform(0.92, 1.08, 3), rng, 0.015) for p in (right, left))
    dominant, other = (right, left) if performer.side > 0 else (left, right)
    return Tracks(dominant, other, np.full_like(t, lean + rng.uniform(-0.05, 0.05)),
                  np.zeros_like(t), np.full_like(t, rng.uniform(0.1, 0.4)), np.zeros((len(t), 3)))


def main_person(frame: np.ndarray) -> np.ndarray:
    """Return (75,) x, y, confidence of the most confident skeleton of a frame (zeros if none)."""
    if not len(frame):
        return np.zeros(75, np.float32)
    return frame[int(frame[..., 3].sum(1).argmax())][:, [0, 1, 3]].ravel()


def raw_keypoint_baseline(train, later) -> float:
    """Per-frame logistic regression on raw (x, y, confidence) keypoints: later-frame accuracy."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    def frames(clips):
        x = [main_person(np.asarray(f, np.float32)) for c in clips for f in c.frames]
        return np.array(x), np.concatenate([c.labels for c in clips])
    x, y = frames(train)
    model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000)).fit(x, y)
    x, y = frames(later)
    return float(np.mean(model.predict(x) == y))


def main(seed: int = 31) -> None:
    """Write the early and later parts of every clip as two datasets; print the baseline."""
    rng = np.random.default_rng(seed)
    early, later = [], []
    for pose in POSES:
        for _ in range(3):
            fps, count = float(rng.choice([5, 10, 15, 30])), int(rng.integers(40, 91))
            performer = sample_performer(rng)
            t = np.arange(count) / fps
            clip = _render(pose_tracks(pose, t, performer, rng), t, performer, rng,
                           np.full(count, pose), f'synthetic pose {pose}')
            clip = to_pixels(clip, rng)
            cut = int(TRAIN_FRACTION * len(clip))
            for part, keep in ((early, slice(0, cut)), (later, slice(cut, None))):
                part.append(SkeletonSequence(clip.stamps[keep], clip.frames[keep], False,
                                             clip.person_ids[keep], clip.labels[keep],
                                             source=clip.source))
    write_dataset('runs/data/pose2d_train', early, classes=list(POSES))
    write_dataset('runs/data/pose2d_later', later, classes=list(POSES))
    print(f'{len(early)} clips of {len(POSES)} postures in runs/data/pose2d_train and '
          f'pose2d_later; per-frame logistic regression on raw keypoints, later frames: '
          f'{raw_keypoint_baseline(early, later):.1%}')


if __name__ == '__main__':
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 31)
