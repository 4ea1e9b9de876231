"""`avar data ...`: generate synthetic data, convert real recordings, inspect files."""
from collections import Counter
from pathlib import Path


def register(commands, bench) -> None:
    """Add `avar data generate|session|convert|info`."""
    parser = commands.add_parser('data', help='synthetic data, recordings and datasets')
    sub = parser.add_subparsers(dest='data_command', required=True)

    gen = sub.add_parser('generate', help='write a synthetic dataset of labelled clips')
    gen.add_argument('--out', required=True, help='dataset directory')
    gen.add_argument('--clips-per-class', type=int, default=100)
    gen.add_argument('--seed', type=int, default=0)
    gen.add_argument('--fps', type=float, default=None,
                     help='frame rate of every clip (default: half 30, half 15 fps)')
    gen.add_argument('--duration', type=float, default=4.0, help='seconds per clip')
    gen.add_argument('--activities', nargs='*', default=None,
                     help='labels (default: every class of config/activities.yaml)')
    gen.set_defaults(handler=generate)

    ses = sub.add_parser('session', help='write a synthetic session (.npz sequence or .mcap bag)')
    ses.add_argument('--out', required=True, help='FILE.npz or FILE.mcap')
    ses.add_argument('--seed', type=int, default=0)
    ses.add_argument('--duration', type=float, default=None,
                     help='seconds (default: one segment per activity)')
    ses.add_argument('--segments', type=int, default=None, help='number of activity segments')
    ses.add_argument('--segment-duration', type=float, nargs=2, default=(8.0, 14.0),
                     metavar=('MIN', 'MAX'))
    ses.add_argument('--fps', type=float, default=30.0)
    ses.add_argument('--speech-rate', type=float, default=0.8)
    ses.add_argument('--contradiction-rate', type=float, default=0.1)
    ses.add_argument('--neutral-rate', type=float, default=0.15)
    ses.set_defaults(handler=session)

    con = sub.add_parser('convert', help='OpenPose dir / bimacs take / bag / npz -> npz, mcap '
                                         'or dataset')
    con.add_argument('input', help='recording to read')
    con.add_argument('--out', required=True,
                     help='FILE.npz, FILE.mcap, or a dataset directory (clips per label run)')
    con.add_argument('--fps', type=float, default=30.0, help='OpenPose / bimacs frame rate')
    con.add_argument('--stamps', default=None, help='OpenPose: file of per-frame stamps (s)')
    con.add_argument('--unit-scale', type=float, default=None,
                     help='OpenPose 3D: factor to metres (0.001 for millimetres)')
    con.add_argument('--label', default=None, help='activity of every frame (e.g. cut)')
    con.add_argument('--ground-truth', default=None, help='bimacs ground-truth JSON')
    con.add_argument('--hand', default='right_hand', choices=('right_hand', 'left_hand'))
    con.set_defaults(handler=convert)

    info = sub.add_parser('info', help='describe a recording or dataset')
    info.add_argument('path')
    info.set_defaults(handler=describe)

    check = bench.add_parser('synthetic', help='generator speed, and how learnable the '
                                               'synthetic activities are (random forest)')
    check.add_argument('--train', type=int, default=150, help='clips per class to train on')
    check.add_argument('--test', type=int, default=40, help='clips per class to test on')
    check.set_defaults(handler=bench_synthetic)


def generate(args) -> int:
    """Write `clips_per_class` synthetic clips per activity as a dataset."""
    import numpy as np

    from avar_ros.core.activities import load_activities
    from avar_ros.core.data.dataset import write_dataset
    from avar_ros.core.data.synthetic import generate_clip

    labels = args.activities or [a.label for a in load_activities()]
    rng = np.random.default_rng(args.seed)
    clips, names = [], []
    for k, label in enumerate(labels):
        for i in range(args.clips_per_class):
            fps = args.fps or (30.0 if i % 2 == 0 else 15.0)
            seed = int(rng.integers(2 ** 31))
            clips.append(generate_clip(label, seed, fps=fps, duration=args.duration))
            names.append(f'{label}_{i:05d}')
    manifest = write_dataset(args.out, clips, names=names, classes=labels)
    print(f'wrote {len(clips)} synthetic clips ({args.clips_per_class} per class, '
          f'{len(labels)} classes) and {manifest}')
    return 0


def _write(sequence, out: Path) -> None:
    from avar_ros.core.data.rosbag import write_bag

    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix == '.mcap':
        write_bag(out, sequence)
    elif out.suffix == '.npz':
        sequence.save(out)
    else:
        raise ValueError(f'{out}: output must end in .npz or .mcap')


def session(args) -> int:
    """Write one synthetic session with speech."""
    from avar_ros.core.data.synthetic import generate_session

    sequence = generate_session(
        args.seed, fps=args.fps, duration=args.duration, segments=args.segments,
        segment_duration=tuple(args.segment_duration), speech_rate=args.speech_rate,
        contradiction_rate=args.contradiction_rate, neutral_rate=args.neutral_rate)
    _write(sequence, Path(args.out))
    print(f'wrote {args.out}: synthetic session, {len(sequence)} frames, '
          f'{sequence.duration:.1f} s, {len(sequence.utterances)} utterances')
    return 0


def convert(args) -> int:
    """Read any recording and write it as npz, mcap or dataset clips."""
    import numpy as np

    from avar_ros.core.data.dataset import split_segments, write_dataset
    from avar_ros.core.data.readers import load_recording, recording_kind

    kind = recording_kind(args.input)
    options = {}
    if kind == 'openpose':
        options = {k: v for k, v in (('stamps', args.stamps), ('unit_scale', args.unit_scale))
                   if v is not None}
    elif kind == 'bimacs':
        options = {'ground_truth': args.ground_truth, 'hand': args.hand}
    sequence = load_recording(args.input, fps=args.fps, **options)
    if args.label:
        sequence.labels = np.full(len(sequence), args.label)
    for path, reason in sequence.skipped:
        print(f'skipped {path}: {reason}')
    out = Path(args.out)
    if out.suffix in ('.npz', '.mcap'):
        _write(sequence, out)
        print(f'wrote {out}: {len(sequence)} frames from {kind} {args.input}')
        return 0
    clips = split_segments(sequence)
    if not clips:
        raise ValueError(f'{args.input}: no labelled frames to make clips of '
                         '(give --label or ground truth)')
    stem = Path(args.input).name
    write_dataset(out, clips, names=[f'{stem}_{i:03d}' for i in range(len(clips))],
                  append=True)
    print(f'added {len(clips)} clips from {kind} {args.input} to dataset {out}')
    return 0


def describe(args) -> int:
    """Print a summary of a recording or a dataset."""
    import numpy as np

    from avar_ros.core.data.dataset import MANIFEST, frame_rate, read_manifest
    from avar_ros.core.data.readers import load_recording, recording_kind

    path = Path(args.path)
    if (path / MANIFEST).is_file():
        manifest = read_manifest(path)
        counts = Counter(e['label'] for e in manifest['files'])
        fps = Counter(round(e['fps']) for e in manifest['files'])
        print(f"dataset {path}: {len(manifest['files'])} clips, classes {manifest['classes']}, "
              f"synthetic: {manifest['synthetic']}")
        print('  per class: ' + ', '.join(f'{k} {v}' for k, v in sorted(counts.items())))
        print('  fps: ' + ', '.join(f'{k} ({v} clips)' for k, v in sorted(fps.items())))
        return 0
    sequence = load_recording(path)
    counts = np.array([len(f) for f in sequence.frames])
    print(f'{recording_kind(path)} {path}: {sequence.source}')
    print(f'  {len(sequence)} frames, {sequence.duration:.2f} s, {frame_rate(sequence):.1f} fps '
          f"nominal, {'3D metres' if sequence.is_3d else '2D pixels'}")
    print(f'  detections per frame: mean {counts.mean():.2f}, max {counts.max()}, '
          f'{int((counts == 0).sum())} frames with none')
    if sequence.labels is not None:
        labels = Counter(str(x) or '(transition)' for x in sequence.labels)
        print('  frame labels: ' + ', '.join(f'{k} {v}' for k, v in sorted(labels.items())))
    print(f'  {len(sequence.utterances)} utterances')
    for u in sequence.utterances:
        print(f'    {u.start:7.2f}-{u.end:7.2f} s  {u.text!r}  names: {u.label}')
    for skipped, reason in sequence.skipped:
        print(f'  skipped {skipped}: {reason}')
    return 0


def clip_features(clip, absolute: bool):
    """Return motion features (body-relative hand/elbow/nose statistics) or mean positions."""
    import numpy as np

    from avar_ros.core.skeleton.body25 import JOINT_INDEX

    joints = [JOINT_INDEX[n] for n in ('RWrist', 'LWrist', 'RElbow', 'LElbow', 'Nose', 'Neck')]
    tracks = np.full((len(clip), len(joints), 3), np.nan)
    for i, frame in enumerate(clip.frames):
        if len(frame):
            person = frame[np.argmax((frame[:, :, 3] > 0).sum(axis=1))]  # ghosts have few joints
            seen = person[joints, 3] > 0
            tracks[i, seen] = person[joints][seen, :3]
    if absolute:
        return np.nanmean(tracks, axis=0).ravel()
    rel = tracks[:, :-1] - tracks[:, -1:]
    step = np.diff(rel, axis=0)
    return np.concatenate([np.nanstd(rel, axis=0).ravel(), np.nanmean(rel, axis=0).ravel(),
                           np.nanmean(np.abs(step), axis=0).ravel(),
                           np.nanmean(np.abs(np.diff(step, axis=0)), axis=0).ravel()])


def bench_synthetic(args) -> int:
    """Time the generator; score a random forest on motion vs. absolute-position features."""
    import time

    import numpy as np
    from sklearn.ensemble import RandomForestClassifier
    from sklearn.metrics import confusion_matrix

    from avar_ros.core.activities import load_activities
    from avar_ros.core.data.synthetic import generate_clip

    labels = [a.label for a in load_activities()]
    clips = {}
    start = time.perf_counter()
    for split, count, offset in (('train', args.train, 0), ('test', args.test, 10 ** 6)):
        clips[split] = [(generate_clip(label, offset + 10 * i + k, fps=30.0 if i % 2 else 15.0),
                         k) for i in range(count) for k, label in enumerate(labels)]
    elapsed = time.perf_counter() - start
    total = sum(len(v) for v in clips.values())
    print(f'generated {total} synthetic 4 s clips (half 30, half 15 fps) in {elapsed:.1f} s '
          f'({elapsed / total * 1e3:.1f} ms per clip)')
    for name, absolute in (('motion features', False), ('absolute position only', True)):
        x = {s: np.nan_to_num([clip_features(c, absolute) for c, _ in v])
             for s, v in clips.items()}
        y = {s: np.array([k for _, k in v]) for s, v in clips.items()}
        model = RandomForestClassifier(300, random_state=0).fit(x['train'], y['train'])
        predicted = model.predict(x['test'])
        print(f'random forest on {name}: test accuracy {np.mean(predicted == y["test"]):.1%} '
              f'({args.train}/{args.test} clips per class)')
        if not absolute:
            print('confusion (rows true, columns predicted): ' + ' '.join(labels))
            for label, row in zip(labels, confusion_matrix(y['test'], predicted)):
                print(f'  {label:>6} ' + ' '.join(f'{v:3d}' for v in row))
    return 0
