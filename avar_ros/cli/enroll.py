"""`avar enroll`, `avar train openset`, `avar evaluate enroll`; open set in `avar evaluate vision`.

See docs/openset.md.
"""
import time
from pathlib import Path

import numpy as np

from avar_ros.cli.main import command_group
from avar_ros.core.vision.openset import SCORES

DEFAULT_MODEL = 'models/vision_default.npz'
# Seeds of the synthetic clips that calibrate and test the open set (used nowhere else).
CALIBRATION_SEED, TEST_SEED = 7001, 7101


def register(commands, bench) -> None:
    """Add the commands."""
    parser = commands.add_parser('enroll', help='add an activity to a vision model from a few '
                                 'example clips (prototype in the embedding, no retraining)')
    parser.add_argument('--model', default=DEFAULT_MODEL, help='model file with an open-set head')
    parser.add_argument('--label', required=True, help='the new class label')
    parser.add_argument('--verb', required=True, help='the word speech names it by')
    parser.add_argument('--synonyms', default='', help='comma-separated other words for it')
    parser.add_argument('--clips', nargs='+', required=True,
                        help='example recordings: CLIP.npz, dataset DIR (manifest.json), BAG')
    parser.add_argument('--out', required=True, help='model file to write (.npz + .json)')
    parser.set_defaults(handler=enroll)

    train = command_group(commands, 'train', 'train models')
    parser = train.add_parser('openset', help="fit the open-set head (prototypes, score, "
                              "threshold) that makes a vision model answer 'unknown'")
    parser.add_argument('--model', default=DEFAULT_MODEL)
    parser.add_argument('--data', default='', help='dataset of the model classes (validation '
                        'clips); default: fresh SYNTHETIC clips')
    parser.add_argument('--unknown', default='', help='dataset of motions that are none of the '
                        'classes (choose the score); default: SYNTHETIC non-kitchen fit types')
    parser.add_argument('--clips-per-class', type=int, default=40,
                        help='synthetic clips per class when --data is not given')
    parser.add_argument('--tpr', type=float, default=None,
                        help='share of known validation windows to accept (default 0.985)')
    parser.add_argument('--score', default=None, choices=SCORES,
                        help='force a score (default: best AUROC on --unknown)')
    parser.add_argument('--out', default='', help='default: overwrite --model')
    parser.set_defaults(handler=train_openset)
    register_evaluation(commands)


def _recordings(paths):
    """Load every clip of CLIP.npz / dataset DIR / bag arguments; return them with their names."""
    from avar_ros.core.data.dataset import load_dataset, MANIFEST
    from avar_ros.core.data.readers import load_recording
    clips = []
    for path in map(Path, paths):
        if path.is_dir() and (path / MANIFEST).is_file():
            clips += [(s, f'{path}: {s.source}') for s in load_dataset(path)]
        else:
            clips.append((load_recording(path), str(path)))
    return clips


def enroll(args) -> int:
    """Add class --label from the example clips; write --out."""
    from avar_ros.core.vision.enrollment import clip_examples, OpenWorldClassifier
    classifier = OpenWorldClassifier.load(args.model)
    start = time.perf_counter()
    windows, provenance = [], []
    for sequence, name in _recordings(args.clips):
        cut = clip_examples(sequence, classifier.model.window_duration)
        windows += cut
        provenance.append(f'{name} ({len(cut)} windows)')
    out = classifier.enrolled(args.label, args.verb, windows, provenance,
                              args.synonyms.split(','))
    seconds = time.perf_counter() - start
    out.save(args.out)
    print(f'wrote {args.out}: classes {out.labels}; {args.label!r} (verb {args.verb!r}) from '
          f'{len(windows)} windows of {len(provenance)} clips in {seconds:.2f} s')
    return 0


def _synthetic(labels, per_label: int, seed: int):
    from avar_ros.core.data.synthetic import generate_clips
    return generate_clips(labels, per_label, seed)


def train_openset(args) -> int:
    """Fit and store the open-set head."""
    from avar_ros.core.data.dataset import load_dataset
    from avar_ros.core.data.synthetic import UNKNOWN_FIT_TYPES
    from avar_ros.core.vision.classifier import VisionClassifier
    from avar_ros.core.vision.enrollment import calibrate
    classifier = VisionClassifier.load(args.model)
    classes = classifier.model.classes
    known = (load_dataset(args.data, classes) if args.data
             else _synthetic(classes, args.clips_per_class, CALIBRATION_SEED))
    unknown = (load_dataset(args.unknown) if args.unknown
               else _synthetic(UNKNOWN_FIT_TYPES, args.clips_per_class, CALIBRATION_SEED + 1))
    source = {'known': args.data or f'SYNTHETIC {args.clips_per_class} clips per class, seed '
              f'{CALIBRATION_SEED}', 'unknown': args.unknown or 'SYNTHETIC '
              f'{list(UNKNOWN_FIT_TYPES)}, seed {CALIBRATION_SEED + 1}'}
    out = calibrate(classifier, known, unknown, args.tpr, args.score, source)
    path = args.out or args.model
    out.save(path)
    head = out.head
    print(f'wrote {path}: score {head.score}, threshold {head.threshold:.4f} (accepts '
          f'{head.fit["tpr"]:.1%} of {head.fit["known_windows"]} known validation windows), '
          f'temperature {head.temperature:.3g}; AUROC on the fit types {head.fit.get("auroc")}')
    return 0


def open_set_report(model_path: str, data: str, unknown: str, split: str) -> str:
    """Return the open-set lines of `avar evaluate vision --unknown DIR`.

    Known windows are those of `data` (the given split of the model's seed); unknown ones every
    window of `unknown` (motions that are none of the classes, e.g. the held-out types).
    """
    from avar_ros.core.data.dataset import load_dataset, sequence_label
    from avar_ros.core.vision.enrollment import labelled_windows, OpenWorldClassifier
    from avar_ros.core.vision.openset import open_set_metrics
    from avar_ros.core.vision.train import SPLITS, split_clips
    classifier = OpenWorldClassifier.load(model_path)
    if classifier.head is None:
        raise ValueError(f'{model_path} has no open-set head: run `avar train openset`')
    model = classifier.model
    known = load_dataset(data, model.classes)
    if split != 'all':
        index = np.array([model.classes.index(sequence_label(s)) for s in known])
        seed = model.info.get('options', {}).get('seed', 0)
        chosen = split_clips(index, seed) == SPLITS.index(split)
        known = [s for s, keep in zip(known, chosen) if keep]
    windows, labels, _ = labelled_windows(model, known, model.hop)
    u_windows, u_labels, _ = labelled_windows(model, load_dataset(unknown), model.hop)
    logits, scores, _ = classifier.outputs(windows)
    u_logits, u_scores, _ = classifier.outputs(u_windows)
    correct = np.asarray(classifier.labels)[np.argmax(logits, 1)] == labels
    m = open_set_metrics(scores, correct, u_scores, classifier.head.threshold)
    types = ', '.join(f'{t} {np.mean(u_scores[u_labels == t] < classifier.head.threshold):.0%}'
                      for t in sorted(set(u_labels)))
    return '\n'.join([
        f'open set ({classifier.head.score} score, threshold {classifier.head.threshold:.4f}; '
        f'{m["known_windows"]} known windows of {data} split {split}, {m["unknown_windows"]} '
        f'unknown windows of {unknown}):',
        f'  AUROC {m["auroc"]:.3f}, FPR at 95 % TPR {m["fpr_at_95_tpr"]:.3f}',
        f'  unknown windows rejected {m["unknown_rejected"]:.1%} ({types})',
        f'  known windows rejected {m["known_rejected"]:.1%}; known accuracy rejection off '
        f'{m["known_accuracy_closed"]:.1%}, on {m["known_accuracy_open"]:.1%} (drop '
        f'{m["known_accuracy_closed"] - m["known_accuracy_open"]:.1%})'])


def register_evaluation(commands) -> None:
    """Add `avar evaluate enroll`."""
    evaluate = command_group(commands, 'evaluate', 'evaluate models')
    parser = evaluate.add_parser('enroll', help='leave-one-class-out enrolment on SYNTHETIC data')
    parser.add_argument('--shots', default='1,5', help='comma-separated clips per enrolment')
    parser.add_argument('--classes', default='', help='held-out classes (default: every one)')
    parser.add_argument('--epochs', type=int, default=6, help='training budget per model')
    parser.add_argument('--train-clips', type=int, default=20, help='per class')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--cache', default='runs/enroll_models',
                        help='where the models trained without each class are kept and reused '
                        "(same classes and budget); '' = train them every time")
    parser.set_defaults(handler=evaluate_enroll)


def evaluate_enroll(args) -> int:
    """Print per-class and mean enrolment figures; the last line is the 5-shot (or last) one."""
    from avar_ros.core.activities import load_activities
    from avar_ros.core.vision.enroll_evaluation import (cached_trainer, EnrolBudget,
                                                        evaluate_enrolment, train_without)
    shots = [int(s) for s in args.shots.split(',') if s.strip()]
    classes = [a.label for a in load_activities()]
    budget = EnrolBudget(train_clips=args.train_clips, epochs=args.epochs, seed=args.seed)
    print(f'leave-one-class-out enrolment on SYNTHETIC data; each model trained on '
          f'{budget.train_clips} clips per class for at most {budget.epochs} epochs (a smaller '
          f'budget than `avar train vision`); open-set head on {budget.calibration_clips} '
          f'calibration clips per old class; {budget.test_clips} test clips per class of fresh '
          'performers; accuracy closed-set (rejection off); models '
          + (f'reused from / kept in {args.cache}' if args.cache else 'trained anew'))

    def show(r):
        print(f"{r['class']:>8}: old-class accuracy before {r['old_accuracy_before']:.3f} "
              f"(model ready in {r['train_seconds']:.0f} s); " + '; '.join(
                  f"{n}-shot recall {s['new_class_recall']:.3f}, old accuracy after "
                  f"{s['old_accuracy_after']:.3f}, enrolment {s['enrol_seconds'] * 1e3:.0f} ms"
                  for n, s in r['shots'].items()), flush=True)
    start = time.perf_counter()
    trainer = cached_trainer(args.cache) if args.cache else train_without
    result = evaluate_enrolment(classes, shots, budget,
                                [c for c in args.classes.split(',') if c], show, trainer)
    print(f'total {time.perf_counter() - start:.0f} s')
    for n in shots:
        m = result['mean'][n]
        print(f"mean {n}-shot: new-class recall {m['new_class_recall']:.3f}, old-class accuracy "
              f"drop {m['old_class_accuracy_drop']:.3f}, enrolment {m['enrol_seconds'] * 1e3:.0f} "
              'ms')
    last = 5 if 5 in shots else shots[-1]
    m = result['mean'][last]
    print(f"enroll: shots={last} new_class_recall={m['new_class_recall']:.2f} "
          f"old_class_accuracy_drop={m['old_class_accuracy_drop']:.2f}")
    return 0
