"""`avar train vision`, `avar train vision-search`, `avar evaluate vision`, `avar bench vision`."""
import csv
import itertools
import json
import time
from dataclasses import fields
from pathlib import Path

import numpy as np

from avar_ros.cli.main import command_group

DEFAULT_MODEL = 'models/vision_default.npz'
TIMED = ('split', 'window_duration', 'train_hop', 'min_frames', 'mirror')  # derived from the data


def register(commands, bench) -> None:
    """Add the vision commands."""
    train = command_group(commands, 'train', 'train the models')
    parser = train.add_parser('vision', help='train the graph-network visual model')
    _training_arguments(parser)
    parser.add_argument('--out', default=DEFAULT_MODEL, help='model file to write (.npz + .json)')
    parser.add_argument('--figures', default='runs/vision',
                        help='directory for curves.png, confusion.png, tsne.png')
    parser.set_defaults(handler=train_vision)

    search = train.add_parser('vision-search', help='small hyperparameter search (thesis grid)')
    _training_arguments(search)
    search.add_argument('--confs', default='conf1,conf2,conf3,conf4')
    search.add_argument('--steps-grid', default='2,3,5', help='message-passing steps to try')
    search.add_argument('--n-frames-grid', default='10', help='window time steps to try')
    search.add_argument('--out', default='runs/vision_search',
                        help='directory for results.md and results.csv')
    search.set_defaults(handler=search_vision, epochs=8, patience=8)

    evaluate = command_group(commands, 'evaluate', 'evaluations whose figures go into the README')
    parser = evaluate.add_parser('vision', help='visual model on a dataset')
    parser.add_argument('--model', default=DEFAULT_MODEL)
    parser.add_argument('--data', required=True, help='dataset directory (manifest.json)')
    parser.add_argument('--split', choices=('test', 'val', 'train', 'all'), default='test',
                        help="clips to use; test/val/train recompute the training run's split "
                             'from the seed in the model file (same dataset only)')
    parser.add_argument('--backend', choices=('numpy', 'torch'), default='numpy')
    parser.add_argument('--unknown', default='', help='dataset of motions that are none of the '
                        'classes: adds the open-set figures (AUROC, FPR@95%%TPR, rejection)')
    parser.set_defaults(handler=evaluate_vision)

    parser = bench.add_parser('vision', help='per-window latency, FLOPs, memory vs ST-GCN')
    parser.add_argument('--model', default=DEFAULT_MODEL,
                        help='model file whose training time and windows to report')
    parser.add_argument('--windows', type=int, default=300, help='timed windows per network')
    parser.add_argument('--no-node', action='store_true', help='skip the vision_node memory part')
    parser.set_defaults(handler=bench_vision)


def _training_arguments(parser) -> None:
    from avar_ros.core.vision.train import TrainOptions
    parser.add_argument('--data', required=True, help='dataset directory (manifest.json)')
    defaults = TrainOptions()
    names = {'train_hop': 'hop'}
    for f in fields(TrainOptions):
        if f.name == 'augment':
            parser.add_argument('--no-augment', dest='augment', action='store_false',
                                help='no class balancing, on-the-fly augmentation, speed variants')
            continue
        kind = float if f.name in ('dropout', 'mirror') else type(getattr(defaults, f.name))
        parser.add_argument(f'--{names.get(f.name, f.name).replace("_", "-")}', dest=f.name,
                            type=kind, default=getattr(defaults, f.name),
                            help=f'default {getattr(defaults, f.name)}')


def _options(args):
    from avar_ros.core.vision.train import TrainOptions
    return TrainOptions(**{f.name: getattr(args, f.name) for f in fields(TrainOptions)})


def _load(data_dir: str, options, speeds=(1.0,)):
    """Dataset -> (classes, windows, data info); fills the timing options derived from the data."""
    from avar_ros.core.data.dataset import load_dataset, read_manifest
    from avar_ros.core.vision.train import class_list, dataset_windows, derive_timing
    manifest = read_manifest(data_dir)
    sequences = load_dataset(data_dir)
    classes = class_list([e['label'] for e in manifest['files']])
    timed = derive_timing(sequences, options)
    for name in TIMED:
        setattr(options, name, getattr(timed, name))
    data = dataset_windows(sequences, classes, options, speeds)
    info = {'root': str(data_dir), 'clips': len(sequences),
            'synthetic': bool(manifest.get('synthetic'))}
    return classes, data, info


def _report(metrics: dict, classes) -> str:
    lines = [f"accuracy {metrics['accuracy']:.1%}, relaxed top-3 accuracy "
             f"{metrics['top3_accuracy']:.1%}, {metrics['windows']} windows",
             'confusion (rows true, columns predicted): ' + ' '.join(classes)]
    for name, row in zip(classes, metrics['confusion']):
        lines.append(f'  {name:>8} ' + ' '.join(f'{v:4d}' for v in row))
    return '\n'.join(lines)


def train_vision(args) -> int:
    """Train, write the model file and the figures, print the test-split figures."""
    from avar_ros.core.vision.figures import write_figures
    from avar_ros.core.vision.model_file import save_model
    from avar_ros.core.vision.train import speed_variants, train
    options = _options(args)
    start = time.perf_counter()
    classes, data, info = _load(args.data, options, speed_variants(options))
    result = train(data, classes, options, info)
    result.model.info['total_seconds'] = round(time.perf_counter() - start, 1)
    save_model(args.out, result.model)
    kind = 'SYNTHETIC data' if info['synthetic'] else 'data'
    name = 'ST-GCN' if options.arch == 'stgcn' else f'{options.conf}, {options.steps} steps'
    paths = write_figures(result, classes, args.figures, f'{name}, {kind}')
    print(f'wrote {args.out} and {Path(args.out).with_suffix(".json")}; figures: '
          + ', '.join(str(p) for p in paths))
    print(f"trained on {kind} in {result.seconds:.0f} s ({result.model.info['epochs_run']} "
          f"epochs, best {result.model.info['best_epoch'] + 1}); windows "
          f"{result.model.info['windows']}")
    held_out = ('test split' if result.held_out == 'test' else
                'validation split (the later part of each clip; no test split by time)')
    print(f'{held_out}: ' + _report(result.test_metrics, classes))
    from avar_ros.core.vision.seeds import baseline_report
    print(baseline_report(data, len(classes), options.seed, result.held_out))
    return 0


def evaluate_vision(args) -> int:
    """Evaluate a model file on a dataset (the model's own windowing and refiner)."""
    from avar_ros.core.vision.classifier import VisionClassifier
    from avar_ros.core.vision.model_file import load_model
    from avar_ros.core.vision.train import metrics, SPLITS, TrainOptions
    model = load_model(args.model)
    classifier = VisionClassifier(model, 'torch' if model.arch == 'stgcn' else args.backend)
    trained = model.info.get('options', {})
    options = TrainOptions(**{k: v for k, v in trained.items()
                              if k in {f.name for f in fields(TrainOptions)}})
    options.n_frames, options.window_duration = model.n_frames, model.window_duration
    if args.split == 'all':
        options.split = 'clips'  # every window of every clip, none lost to a time cut
    classes, data, info = _load(args.data, options)
    if list(classes) != list(model.classes):
        raise ValueError(f'dataset classes {classes} differ from the model classes '
                         f'{model.classes}')
    if args.split != 'all':
        data = data.subset(data.window_split(options.seed) == SPLITS.index(args.split))
        if not len(data.labels):
            raise ValueError(f'no {args.split} windows in {args.data}: a model split by time '
                             '(few clips per class) has no test split; use --split val or all')
    from avar_ros.core.vision.classifier import normalised_features, softmax
    features = normalised_features(model, data.stamps, data.joints)
    logits = np.concatenate([classifier.logits(features[i:i + 256])
                             for i in range(0, len(features), 256)])
    result = metrics(softmax(logits), data.labels, len(classes))
    kind = 'SYNTHETIC ' if info['synthetic'] else ''
    print(f'{args.model} on {kind}{args.data}, split {args.split}: ' + _report(result, classes))
    if args.unknown:
        from avar_ros.cli.enroll import open_set_report
        print(open_set_report(args.model, args.data, args.unknown, args.split))
    return 0


def search_vision(args) -> int:
    """Train every grid point for a few epochs; write results.md and results.csv."""
    from avar_ros.core.vision.train import speed_variants, train
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = _options(args)
    rows, cache = [], {}
    grid = list(itertools.product(args.confs.split(','), [int(s) for s in
                                  args.steps_grid.split(',')],
                                  [int(n) for n in args.n_frames_grid.split(',')]))
    for conf, steps, n_frames in grid:
        options = _options(args)
        options.conf, options.steps, options.n_frames = conf, steps, n_frames
        if n_frames not in cache:
            cache[n_frames] = _load(args.data, options, speed_variants(options)), options
        (classes, data, info), timed = cache[n_frames]
        for name in TIMED:
            setattr(options, name, getattr(timed, name))
        result = train(data, classes, options, info, progress=False)
        rows.append({'conf': conf, 'steps': steps, 'n_frames': n_frames,
                     'epochs': result.model.info['epochs_run'],
                     'val_accuracy': round(result.val_metrics['accuracy'], 4),
                     'test_accuracy': round(result.test_metrics['accuracy'], 4),
                     'test_top3': round(result.test_metrics['top3_accuracy'], 4),
                     'train_seconds': round(result.seconds, 1)})
        print(json.dumps(rows[-1]), flush=True)
    with open(out / 'results.csv', 'w', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    kind = 'SYNTHETIC' if cache[next(iter(cache))][0][2]['synthetic'] else 'given'
    header = (f'Vision hyperparameter search on {kind} data ({args.data}), '
              f'{base.epochs} epochs max, lr {base.lr}, seed {base.seed}; '
              'ranked by validation accuracy.\n\n')
    table = ['| ' + ' | '.join(rows[0]) + ' |', '|' + '---|' * len(rows[0])]
    for row in sorted(rows, key=lambda r: -r['val_accuracy']):
        table.append('| ' + ' | '.join(str(v) for v in row.values()) + ' |')
    (out / 'results.md').write_text(header + '\n'.join(table) + '\n')
    print(header + '\n'.join(table))
    return 0


def bench_vision(args) -> int:
    """Latency, FLOPs, share of peak and memory: conf1..conf4 (numpy, torch) vs ST-GCN."""
    from avar_ros.core.vision.bench import run_benchmark
    memory = None if args.no_node else node_memory(args.model)
    print(run_benchmark(args.model, args.windows, memory))
    return 0


def node_memory(model_path: str) -> dict:
    """Return the VmRSS (MB) of a vision_node process per backend, once it loaded its model."""
    import tempfile

    from avar_ros.cli.processes import resident_mb, start_node, stop_node
    out = {}
    for backend in ('numpy', 'torch'):
        log = Path(tempfile.mkdtemp()) / 'vision_node.log'
        process = start_node('vision_node', ['-p', f'backend:={backend}',
                                             '-p', f'model_path:={Path(model_path).resolve()}'],
                             log)
        deadline = time.monotonic() + 60
        while 'backend' not in (log.read_text() if log.exists() else ''):
            if process.poll() is not None or time.monotonic() > deadline:
                stop_node(process)
                raise RuntimeError(f'vision_node did not load its model: {log.read_text()}')
            time.sleep(0.2)
        time.sleep(1.0)
        out[backend] = resident_mb(process.pid)
        stop_node(process)
    return out
