"""The floor test's protocol on other seeds: spread, and which windows fail (SYNTHETIC data).

Same protocol as test/core/vision/test_vision_floor.py (12 clips of 4 s per class, fps drawn from
15/30, hop half a window), on seeds other than the floor's (7301) and the reported one (999).
Per window it records the clip's fps, the window's start in the clip, and the performer and
motion parameters the clip was drawn with, and prints the error rate split by each of them.

Usage: python docs/vision_search/floor_spread.py [--model M.npz] [--seeds 8001,8002,...]
"""
import argparse
from pathlib import Path

import numpy as np

from avar_ros.core.data.synthetic import generate_clip, sample_performer
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.window import SlidingWindows

ROOT = Path(__file__).resolve().parents[2]
CLIPS_PER_CLASS = 12


def floor_windows(classifier, seed, clips_per_class=CLIPS_PER_CLASS, duration=4.0):
    """Return one record per window of the floor protocol with `seed`."""
    model = classifier.model
    rng = np.random.default_rng(seed)
    records = []
    for label in model.classes:
        for _ in range(clips_per_class):
            clip_seed = int(rng.integers(2 ** 31))
            fps = float(rng.choice([15.0, 30.0]))
            clip = generate_clip(label, clip_seed, fps=fps, duration=duration)
            performer = sample_performer(np.random.default_rng(clip_seed))
            stamps, joints = PoseRefiner().refine_sequence(clip)
            cutter = SlidingWindows(model.window_duration, model.window_duration / 2)
            windows = [w for w in cutter.windows(stamps, joints) if w.skip_reason is None]
            if not windows:
                continue
            probabilities = classifier.probabilities([(w.stamps, w.joints) for w in windows])
            first = int(stamps[0])
            for w, p in zip(windows, probabilities):
                records.append({
                    'seed': seed, 'label': label, 'predicted': model.classes[int(p.argmax())],
                    'fps': fps, 'start': round((w.start - first) / 1e9, 1),
                    'left': performer.side < 0, 'height': performer.height,
                    'yaw': abs(performer.yaw), 'depth': performer.position[1],
                    'pitch': performer.camera_pitch, 'noise': performer.noise,
                    'clip': f'{seed}/{clip_seed}'})
    return records


def summary(records, classes):
    """Return printable lines: accuracy per seed and class, and error rates by condition."""
    lines = []
    seeds = sorted({r['seed'] for r in records})
    lines.append('seed   windows  accuracy  ' + ' '.join(f'{c:>6}' for c in classes))
    for seed in seeds + ['all']:
        rows = [r for r in records if seed == 'all' or r['seed'] == seed]
        ok = np.array([r['label'] == r['predicted'] for r in rows])
        per = [np.mean([r['label'] == r['predicted'] for r in rows if r['label'] == c])
               for c in classes]
        lines.append(f'{seed!s:>5} {len(rows):8d} {ok.mean():8.1%}  '
                     + ' '.join(f'{v:6.1%}' for v in per))
    ok = np.array([r['label'] == r['predicted'] for r in records])
    lines.append('error rate by condition (windows):')
    for key in ('fps', 'start', 'left'):
        for value in sorted({r[key] for r in records}):
            members = np.array([r[key] == value for r in records])
            lines.append(f'  {key}={value}: {1 - ok[members].mean():.1%} of {members.sum()}')
    for key in ('height', 'yaw', 'depth', 'pitch', 'noise'):
        values = np.array([r[key] for r in records])
        low = values <= np.median(values)
        lines.append(f'  {key} <= median {np.median(values):.3f}: {1 - ok[low].mean():.1%}, '
                     f'above: {1 - ok[~low].mean():.1%}')
    confusions = {}
    for r in records:
        if r['label'] != r['predicted']:
            key = f"{r['label']}->{r['predicted']}"
            confusions[key] = confusions.get(key, 0) + 1
    lines.append('confusions: ' + ', '.join(f'{k} {v}' for k, v in sorted(
        confusions.items(), key=lambda kv: -kv[1])))
    wrong_clips = {}
    for r in records:
        wrong_clips.setdefault(r['clip'], []).append(r['label'] == r['predicted'])
    bad = sum(1 for v in wrong_clips.values() if not any(v))
    lines.append(f'clips with every window wrong: {bad} of {len(wrong_clips)}')
    return lines


def main() -> None:
    """Print the spread of the floor protocol over seeds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', default=str(ROOT / 'models' / 'vision_default.npz'))
    parser.add_argument('--seeds', default='8001,8002,8003,8004,8005')
    parser.add_argument('--clips-per-class', type=int, default=CLIPS_PER_CLASS)
    args = parser.parse_args()
    classifier = VisionClassifier.load(args.model)
    records = []
    for seed in (int(s) for s in args.seeds.split(',')):
        if seed in (7301, 999):
            raise SystemExit(f'seed {seed} is reserved (floor test / reported figure)')
        records += floor_windows(classifier, seed, args.clips_per_class)
    print('\n'.join(summary(records, classifier.model.classes)))


if __name__ == '__main__':
    main()
