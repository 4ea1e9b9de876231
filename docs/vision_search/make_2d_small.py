"""SYNTHETIC 2D stand-in closer to the held-back real set: many classes, few short clips each.

The real set: OpenPose BODY_25 recordings of people, 2D pixels (y down), missing joints as zeros,
many classes, short clips at a low frame rate, a few clips per class, the later part of each
recording evaluated. Here: 43 classes, 36 held postures (every pair of the six wrist spots of
make_2d_pose.py for the right and the left arm, a small lean) and the 7 non-kitchen motions of
make_2d_timesplit.py (idle, wave, drink, crouch, point, stretch, phone), 2-4 recordings per
class of 3-8 s, stamped at the true frame rate (5 fps, or 15 / 30 fps), projected to pixels by a
camera drawn per recording with the person at different places and distances (focal 400-1100 px,
image centre 150-500 px across), the camera panning up to 40 px during a third of the recordings,
and 3 % of the joints of every frame missing as zeros on top of the generator's misses. Each
recording is split in time: its first 70 % into <out>_train, the rest into <out>_later.

    python docs/vision_search/make_2d_small.py [--fps 5 or 15,30] [--seed S] [--out PREFIX]
"""
import argparse
import sys
from pathlib import Path

import numpy as np

from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.data.synthetic import _hold, _render, generate_clip, sample_performer, Tracks

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_2d_pose import SPOTS  # noqa: E402
from make_2d_timesplit import OTHERS  # noqa: E402

POSTURES = [f'{right}_{left}' for right in SPOTS for left in SPOTS]
TRAIN_FRACTION = 0.7
DROP = 0.03   # extra share of missing joints per frame


def posture_tracks(name: str, t: np.ndarray, performer, rng) -> Tracks:
    """Return the tracks of a held posture '<right spot>_<left spot>' for `performer`."""
    right_spot, left_spot = name.split('_')
    h = performer.height
    right = np.array(SPOTS[right_spot]) * h
    left = np.array(SPOTS[left_spot]) * (-h, h, h)
    right, left = (_hold(t, p * rng.uniform(0.92, 1.08, 3), rng, 0.015) for p in (right, left))
    dominant, other = (right, left) if performer.side > 0 else (left, right)
    return Tracks(dominant, other, np.full_like(t, rng.uniform(0.0, 0.15)), np.zeros_like(t),
                  np.full_like(t, rng.uniform(0.1, 0.4)), np.zeros((len(t), 3)))


def to_pixels(clip: SkeletonSequence, rng: np.random.Generator) -> SkeletonSequence:
    """Project to pixels with a camera drawn per recording (place, distance, pan); drop joints."""
    focal = rng.uniform(400, 1100)
    centre = np.array([rng.uniform(150, 500), rng.uniform(180, 300)])
    pan = rng.uniform(-40, 40, 2) * (rng.uniform() < 1 / 3)
    frames = []
    for i, frame in enumerate(clip.frames):
        frame = np.asarray(frame, np.float32).copy()
        if len(frame):
            frame[0, rng.uniform(size=25) < DROP] = 0.0
        seen = frame[..., 3:] > 0
        z = np.maximum(frame[..., 2:3], 0.1)
        shift = centre + pan * i / max(len(clip.frames) - 1, 1)
        frame[..., :2] = np.where(seen, focal * frame[..., :2] / z + shift, 0.0)
        frame[..., 2] = 0.0
        frames.append(frame)
    return SkeletonSequence(clip.stamps, frames, False, clip.person_ids, clip.labels,
                            source=f'{clip.source}; 2D projection')


def recording(label: str, fps: float, duration: float, rng) -> SkeletonSequence:
    """Return one raw 3D recording of a posture or a motion."""
    if label in OTHERS:
        return generate_clip(label, int(rng.integers(2 ** 31)), fps=fps, duration=duration)
    performer = sample_performer(rng)
    t = np.arange(int(round(duration * fps))) / fps
    return _render(posture_tracks(label, t, performer, rng), t, performer, rng,
                   np.full(len(t), label), f'synthetic posture {label}')


def main(argv=None) -> None:
    """Write the early and later parts of every recording as two datasets."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--fps', default='5', help='comma-separated frame rates drawn from')
    parser.add_argument('--seed', type=int, default=41)
    parser.add_argument('--out', default='runs/data/small2d5')
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    rates = [float(f) for f in args.fps.split(',')]
    labels = POSTURES + list(OTHERS)
    early, later = [], []
    for label in labels:
        for _ in range(int(rng.integers(2, 5))):
            clip = to_pixels(recording(label, float(rng.choice(rates)), rng.uniform(3, 8), rng),
                             rng)
            cut = int(TRAIN_FRACTION * len(clip))
            for part, keep in ((early, slice(0, cut)), (later, slice(cut, None))):
                part.append(SkeletonSequence(clip.stamps[keep], clip.frames[keep], False,
                                             clip.person_ids[keep], clip.labels[keep],
                                             source=clip.source))
    write_dataset(f'{args.out}_train', early, classes=labels)
    write_dataset(f'{args.out}_later', later, classes=labels)
    print(f'{len(early)} recordings of {len(labels)} classes at {args.fps} fps in '
          f'{args.out}_train and {args.out}_later')


if __name__ == '__main__':
    main()
