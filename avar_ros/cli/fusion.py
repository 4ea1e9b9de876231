"""`avar train fusion` (fit the audio temperature and the fusion weights) and `avar bench fusion`.

The samples are the vision model's own validation and test windows (its split, its seed): the
fusion trains on validation windows (the vision model never trained on them, so its outputs there
are honest) and is scored on test windows. Each window gets a synthetic spoken line or silence
(`avar_ros.core.fusion.samples`), classified by the real audio model; some lines are heard with a
recogniser confidence below 1 (and then sometimes misheard). The fitted audio temperature is
stored in the fusion model file, where the audio node reads it.
"""
import json
from pathlib import Path

from avar_ros.cli.main import command_group

# Paths are relative to the working directory (the repository root when training, as for vision).
VISION_MODEL = 'models/vision_default.npz'
FUSION_MODEL = 'models/fusion_default.npz'
FIGURE = 'docs/figures/fusion.png'
KIND_RATES = (0.3, 0.45, 0.1, 0.15)  # silent, right, neutral, wrong
UNSURE = 0.3  # share of spoken lines heard with a recogniser confidence below 1


def register(commands, bench) -> None:
    """Add `avar train fusion`."""
    train = command_group(commands, 'train', 'train the models')
    parser = train.add_parser('fusion', help='fit the fusion weights and the audio temperature '
                                             'on aligned (synthetic) samples')
    parser.add_argument('--vision-model', default=VISION_MODEL,
                        help='vision model file (its split and data are used)')
    parser.add_argument('--data', default=None,
                        help='dataset the vision model was trained on (default: as recorded in '
                             'the vision model file)')
    parser.add_argument('--fasttext-model', default=None,
                        help='fastText model of the audio classifier (default: '
                             '$AVAR_FASTTEXT_MODEL)')
    parser.add_argument('--output', default=FUSION_MODEL, help='fusion model file (.npz + .json)')
    parser.add_argument('--figure', default=FIGURE,
                        help='PNG of the confusion matrices (empty: none)')
    parser.add_argument('--json', default=None, help='also write every figure to this file')
    parser.add_argument('--rates', type=float, nargs=4, default=KIND_RATES,
                        metavar=('SILENT', 'RIGHT', 'NEUTRAL', 'WRONG'),
                        help='share of windows with no speech, a line naming the right '
                             'activity, a neutral line, a line naming a wrong activity')
    parser.add_argument('--repeats', type=int, default=3,
                        help='speech draws per window (validation and test): more samples, '
                             'steadier figures')
    parser.add_argument('--unsure', type=float, default=UNSURE,
                        help='share of spoken lines heard with a confidence below 1 (and then '
                             'misheard with probability 1 - confidence)')
    parser.add_argument('--temperature-start', type=float, default=None,
                        help='audio temperature the fit starts from (default: '
                             'DEFAULT_AUDIO_TEMPERATURE of avar_ros.core.fusion.model); 100 '
                             'epochs of Adam move it, they do not converge it')
    parser.add_argument('--epochs', type=int, default=100)
    parser.add_argument('--lr', type=float, default=1e-3)
    parser.add_argument('--shrinkage', type=float, default=None,
                        help='pull of the per-class weights toward one weight per source '
                             '(default: DEFAULT_SHRINKAGE of avar_ros.core.fusion.training)')
    parser.add_argument('--seed', type=int, default=0)
    parser.set_defaults(handler=train_fusion)

    parser = bench.add_parser('fusion', help='latency that audio_grace costs (installed '
                                             'fusion_node over Fast DDS)')
    parser.add_argument('--grace', type=float, nargs='+', default=(0.0, 0.5, 1.0),
                        help='audio_grace values to measure, seconds')
    parser.add_argument('--windows', type=int, default=40, help='vision results per value')
    parser.set_defaults(handler=bench_fusion)


def vision_probabilities(args):
    """Return the vision model's classes, its (y, p) on the validation and test windows, data info.

    The windows are rebuilt as the vision training built them (its options, refiner and windowing)
    and split with its seed, so these are windows the vision model never trained on.
    """
    from dataclasses import fields

    import numpy as np

    from avar_ros.core.data.dataset import load_dataset, read_manifest
    from avar_ros.core.vision.classifier import normalised_features, softmax, VisionClassifier
    from avar_ros.core.vision.train import class_list, clip_windows, SPLITS, split_clips, \
        TrainOptions
    classifier = VisionClassifier.load(args.vision_model)
    model = classifier.model
    known = {f.name for f in fields(TrainOptions)}
    options = TrainOptions(**{k: v for k, v in model.info.get('options', {}).items()
                              if k in known})
    data_dir = args.data or model.info.get('data', {}).get('root')
    if not data_dir:
        raise ValueError(f'{args.vision_model} records no dataset: give --data')
    manifest = read_manifest(data_dir)
    if class_list([e['label'] for e in manifest['files']]) != list(model.classes):
        raise ValueError(f'dataset {data_dir} has other classes than the vision model '
                         f'{model.classes}: its split cannot be rebuilt')
    data = clip_windows(load_dataset(data_dir), model.classes, options)
    split = split_clips(data.clip_labels, options.seed)[data.clips]
    parts = []
    for name in ('val', 'test'):
        part = data.subset(split == SPLITS.index(name))
        features = normalised_features(model, part.stamps, part.joints)
        logits = np.concatenate([classifier.logits(features[i:i + 256])
                                 for i in range(0, len(features), 256)])
        parts.append((part.labels, softmax(logits)))
    info = {'root': str(data_dir), 'synthetic': bool(manifest.get('synthetic'))}
    return list(model.classes), parts[0], parts[1], info


def audio_classifier(args, activities):
    """Return the audio classifier as the audio node builds it (config/audio_classifier.yaml).

    Its temperature does not matter here: the samples keep the similarities, not p_a.
    """
    import os

    from avar_ros.cli.audio import config_defaults
    from avar_ros.core.audio.classifier import AudioClassifier
    from avar_ros.core.audio.vectors import FastTextVectors
    from avar_ros.core.audio.wordnet import WordNetCues
    params = config_defaults()
    path = args.fasttext_model or params['model_path'] or os.environ.get('AVAR_FASTTEXT_MODEL')
    if not path:
        raise ValueError('no --fasttext-model and $AVAR_FASTTEXT_MODEL is unset '
                         '(source scripts/env.sh)')
    cues = WordNetCues.load(activities) if params['wordnet_cues'] else None
    return AudioClassifier(FastTextVectors(path), activities,
                           min_similarity=params['min_similarity'], max_chars=params['max_chars'],
                           resolve_light_verbs=params['light_verb_resolution'], cues=cues)


def evaluate_all(test, model, classes):
    """Return the test figures of vision, audio, untrained and trained fusion, and by kind."""
    import numpy as np

    from avar_ros.core.fusion.model import FusionModel
    from avar_ros.core.fusion.samples import KINDS
    from avar_ros.core.fusion.training import audio_probabilities, evaluate
    p_audio = audio_probabilities(test.similarities, test.has_speech, model.audio_temperature,
                                  test.confidence)
    fused = model.fuse(test.p_vision, p_audio)
    results = {'vision alone': evaluate(test.y, test.p_vision, classes),
               'audio alone': evaluate(test.y, p_audio, classes),
               'fused, unit weights': evaluate(
                   test.y, FusionModel.unit(classes).fuse(test.p_vision, p_audio), classes),
               'fused, confidence ignored': evaluate(test.y, model.fuse(
                   test.p_vision, audio_probabilities(test.similarities, test.has_speech,
                                                      model.audio_temperature)), classes),
               'fused (trained)': evaluate(test.y, fused, classes)}
    by_kind = {}
    masks = [(kind, test.kind == kind) for kind in KINDS]
    for kind, mask in masks + [('unsure', test.confidence < 1.0)]:
        if np.any(mask):
            by_kind[kind] = {'windows': int(mask.sum()), **{
                name: evaluate(test.y[mask], p[mask], classes)['accuracy']
                for name, p in (('vision', test.p_vision), ('fused', fused))}}
    return results, by_kind


def print_report(results, by_kind, classes) -> None:
    """Print overall and per-class accuracy of every model, and accuracy by what was said."""
    print(f'{"test samples":<26} {"acc":>6} {"NLL":>6}  '
          + ' '.join(f'{c[:5]:>5}' for c in classes))
    for name, result in results.items():
        cells = ' '.join(f'{result["per_class"][label]:5.2f}' for label in classes)
        print(f'{name:<26} {result["accuracy"]:6.3f} {result["nll"]:6.3f}  {cells}')
    print('by what was said: ' + ', '.join(
        f'{kind} ({v["windows"]}): vision {v["vision"]:.3f} -> fused {v["fused"]:.3f}'
        for kind, v in by_kind.items()))


def train_fusion(args) -> int:
    """Build the samples, learn T and the weights, report, write the model and the figure."""
    import numpy as np

    from avar_ros.core.activities import load_activities
    from avar_ros.core.fusion.model import config_path, DEFAULT_AUDIO_TEMPERATURE, FusionModel
    from avar_ros.core.fusion.samples import build_samples, KINDS
    from avar_ros.core.fusion.training import DEFAULT_SHRINKAGE, train_fusion as learn
    if args.json and Path(args.json).resolve() == config_path(args.output).resolve():
        raise ValueError(f'--json {args.json} would overwrite the model\'s own .json')
    classes, (y_val, p_val), (y_test, p_test), data = vision_probabilities(args)
    by_label = {a.label: a for a in load_activities()}
    missing = [c for c in classes if c not in by_label]
    if missing:
        raise ValueError(f'vision classes {missing} are not in config/activities.yaml')
    activities = [by_label[c] for c in classes]
    classifier = audio_classifier(args, activities)
    FusionModel.unit(classes).check_labels(classifier.labels, 'audio model')
    rng = np.random.default_rng(args.seed)
    fit = build_samples(np.tile(y_val, args.repeats), np.tile(p_val, (args.repeats, 1)),
                        activities, classifier, rng, args.rates, 'train', args.unsure)
    test = build_samples(np.tile(y_test, args.repeats), np.tile(p_test, (args.repeats, 1)),
                         activities, classifier, rng, args.rates, 'test', args.unsure)
    start = args.temperature_start or DEFAULT_AUDIO_TEMPERATURE
    model, history = learn(classes, fit.p_vision, fit.similarities, fit.has_speech, fit.y,
                           start, epochs=args.epochs, lr=args.lr, seed=args.seed,
                           confidence=fit.confidence,
                           shrinkage=DEFAULT_SHRINKAGE if args.shrinkage is None
                           else args.shrinkage)
    results, by_kind = evaluate_all(test, model, classes)
    kind = 'SYNTHETIC' if data['synthetic'] else 'recorded'
    print(f'{kind} skeletons + synthetic speech; {args.repeats} speech draws per window: '
          f'fitted on {len(y_val)} validation windows ({len(fit.y)} samples), scored on '
          f'{len(y_test)} test windows ({len(test.y)} samples); loss {history[0]:.3f} -> '
          f'{history[-1]:.3f}; audio temperature {start:g} -> '
          f'{model.audio_temperature:.4f}')
    print_report(results, by_kind, classes)
    print(f'w_audio  {np.round(model.w_audio, 2).tolist()}')
    print(f'w_vision {np.round(model.w_vision, 2).tolist()}')
    model.info.update({
        'data': {**data, 'speech': 'synthetic spoken lines (avar_ros.core.data.spoken_lines)'},
        'vision_model': Path(args.vision_model).name, 'rates': dict(zip(KINDS, args.rates)),
        'repeats': args.repeats, 'seed': args.seed, 'unsure': args.unsure,
        'audio_temperature_start': start,
        'test': {name: {k: r[k] for k in ('accuracy', 'nll', 'per_class')}
                 for name, r in results.items()},
        'test_by_kind': by_kind})
    model.save(args.output)
    print(f'wrote {args.output} (+ .json), audio temperature {model.audio_temperature:.4f} '
          '(the audio node reads it from there)')
    if args.figure:
        from avar_ros.core.fusion.figures import confusion_figure
        shown = {k: v for k, v in results.items() if k != 'fused, confidence ignored'}
        confusion_figure(shown, classes, args.figure, f'fusion, {kind} skeletons + synthetic '
                         f'speech: {len(y_test)} test windows x {args.repeats} speech draws',
                         by_kind)
        print(f'wrote {args.figure}')
    if args.json:
        Path(args.json).write_text(json.dumps({'results': results, 'by_kind': by_kind,
                                               'loss': history}, indent=1))
    return 0


def bench_fusion(args) -> int:
    """Vision-result-to-Activity latency of the installed fusion_node for each audio_grace."""
    import numpy as np
    print('fusion_node over Fast DDS, vision results at 5 Hz: send-to-receive latency, ms '
          '(silent: no speech at all; speech after: an utterance that ended after the window '
          'arrives 0.1 s after its vision result)')
    print('| audio_grace (s) | silent: median | silent: max | speech after: median |\n'
          '|---|---|---|---|')
    for grace in args.grace:
        silent = np.asarray(_grace_latencies(grace, args.windows, False)) * 1e3
        speech = np.asarray(_grace_latencies(grace, args.windows, True)) * 1e3
        print(f'| {grace:g} | {np.median(silent):.1f} | {silent.max():.1f} | '
              f'{np.median(speech):.1f} |')
    return 0


def _grace_latencies(grace, windows, speech_after):
    """Seconds from publishing each vision result to receiving its Activity."""
    import time

    import numpy as np
    import rclpy

    from avar_msgs.msg import Activity, ActivityProbabilities
    from avar_ros.cli.processes import start_node, stop_node
    from avar_ros.core.activities import load_activities, Prediction
    from avar_ros.ros import qos, topics
    from avar_ros.ros.conversions import probabilities_message

    labels = tuple(a.label for a in load_activities())
    p = np.full(len(labels), 1.0 / len(labels))

    def message(source, end, start):
        return probabilities_message(Prediction(labels, p, labels[0], float(p[0])), end, start,
                                     source)
    process = start_node('fusion_node', ['-p', f'audio_grace:={grace}'])
    rclpy.init()
    node = rclpy.create_node('bench_fusion')
    received = {}
    node.create_subscription(Activity, topics.ACTIVITY, lambda m: received.setdefault(
        m.header.stamp.sec, time.perf_counter()), qos.RESULTS)
    vision = node.create_publisher(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                   qos.RESULTS)
    audio = node.create_publisher(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
    sent = {}
    try:
        deadline = time.monotonic() + 60
        while (vision.get_subscription_count() == 0 or audio.get_subscription_count() == 0
               or node.count_publishers(topics.ACTIVITY) == 0):
            if time.monotonic() > deadline or process.poll() is not None:
                raise RuntimeError('fusion_node did not come up within 60 s')
            rclpy.spin_once(node, timeout_sec=0.1)
        for i in range(windows):
            end = 1000 + 2 * i
            sent[end] = time.perf_counter()
            vision.publish(message('vision', end, end - 2))
            for half in range(2):  # 0.2 s per vision result: 5 per second
                stop = time.monotonic() + 0.1
                while time.monotonic() < stop:
                    rclpy.spin_once(node, timeout_sec=0.01)
                if speech_after and half == 0:
                    audio.publish(message('audio', end + 0.5, end + 0.1))
        stop = time.monotonic() + grace + 2.0
        while time.monotonic() < stop and len(received) < windows:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.shutdown()
        stop_node(process)
    return [received[k] - sent[k] for k in sent if k in received]
