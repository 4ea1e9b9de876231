"""`avar train vision-seeds` (intervals over seeds), `avar evaluate vision-compare` (the table)."""
import json
from dataclasses import replace
from pathlib import Path

from avar_ros.cli.main import command_group
from avar_ros.cli.vision import _load, _options, _training_arguments


def register(commands, bench) -> None:
    """Add the seeds and comparison commands."""
    train = command_group(commands, 'train', 'train the models')
    parser = train.add_parser('vision-seeds', help='train one configuration with several seeds: '
                              'test accuracy per window and per clip with 95 %% intervals, '
                              'beside LR / RF baselines on the same splits')
    _training_arguments(parser)
    parser.add_argument('--seeds', default='0,1,2', help='comma-separated seeds (>= 3 for an '
                        'interval); each draws its own split and initialisation')
    parser.add_argument('--fresh', default='', help='dataset also evaluated on every window '
                        '(e.g. freshly generated performers)')
    parser.add_argument('--no-baselines', dest='baselines', action='store_false',
                        help='skip the logistic regression and random forest')
    parser.add_argument('--out', default='runs/vision_seeds/summary.json',
                        help='JSON summary; the seed<k>.npz model files go beside it')
    parser.set_defaults(handler=train_seeds)

    parser = train.add_parser('vision-seeds-combine', help='one summary with intervals from '
                              'vision-seeds summaries of the same configuration (seeds run in '
                              'parallel)')
    parser.add_argument('summaries', nargs='+', help='summary.json files')
    parser.add_argument('--out', required=True, help='combined JSON summary')
    parser.set_defaults(handler=combine_seeds)

    evaluate = command_group(commands, 'evaluate', 'evaluations whose figures go into the README')
    parser = evaluate.add_parser('vision-compare', help='vision models and LR / RF baselines on '
                                 'the same windows: accuracy, parameters, ms per window')
    parser.add_argument('--models', required=True, help='comma-separated model files; the '
                        "first one's training split trains the baselines")
    parser.add_argument('--data', required=True, help='dataset evaluated on every window')
    parser.add_argument('--session', default='', help='session recording (.npz): its windows '
                        'wholly inside one activity, cut as vision_node cuts them')
    parser.add_argument('--train-data', default='', help="the first model's training dataset "
                        '(default: the one its model file records)')
    parser.add_argument('--timing-windows', type=int, default=200)
    parser.add_argument('--out', default='', help='also write the table (markdown) and the rows '
                        '(.json beside it) here')
    parser.set_defaults(handler=compare_vision)


def train_seeds(args) -> int:
    """Train once per seed; print and write the per-seed figures and the intervals."""
    from avar_ros.core.vision.seeds import markdown, run_seeds
    from avar_ros.core.vision.train import speed_variants
    options = _options(args)
    seeds = [int(s) for s in args.seeds.split(',') if s.strip()]
    if not seeds:
        raise ValueError('--seeds needs at least one seed')
    classes, data, info = _load(args.data, options, speed_variants(options))
    others = {}
    if args.fresh:
        fresh_classes, fresh, _ = _load(args.fresh, replace(options, split='clips'))
        if fresh_classes != classes:
            raise ValueError(f'{args.fresh}: classes {fresh_classes} differ from {classes}')
        others['fresh'] = fresh
    out = Path(args.out)
    summary = run_seeds(data, classes, options, seeds, info, others, out.parent,
                        args.baselines, log=lambda line: print(line, flush=True))
    summary['fresh_data'] = args.fresh
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(summary, indent=1) + '\n')
    kind = 'SYNTHETIC data' if info['synthetic'] else 'data'
    print(f'{kind} {args.data}; wrote {out}\n' + markdown(summary))
    return 0


def combine_seeds(args) -> int:
    """Merge the runs of several summaries and recompute the intervals over all their seeds."""
    from avar_ros.core.vision.seeds import combine, markdown
    summary = combine([json.loads(Path(p).read_text()) for p in args.summaries])
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(summary, indent=1) + '\n')
    print(f'wrote {args.out}\n' + markdown(summary))
    return 0


def compare_vision(args) -> int:
    """Print (and write) the comparison table of the models and baselines."""
    from dataclasses import fields

    from avar_ros.core.data.sequence import SkeletonSequence
    from avar_ros.core.vision.comparison import compare, session_windows, table
    from avar_ros.core.vision.model_file import load_model
    from avar_ros.core.vision.seeds import split_parts
    from avar_ros.core.vision.train import speed_variants, TrainOptions
    paths = [p for p in args.models.split(',') if p]
    cache, models = {}, {}
    for path in paths:
        model = load_model(path)
        trained = model.info.get('options', {})
        options = TrainOptions(**{k: v for k, v in trained.items()
                                  if k in {f.name for f in fields(TrainOptions)}})
        options.n_frames, options.window_duration = model.n_frames, model.window_duration
        key = (options.n_frames, options.window_duration, options.train_hop,
               options.min_frames, model.hop)
        if key not in cache:
            classes, data, info = _load(args.data, replace(options, split='clips'))
            if classes != list(model.classes):
                raise ValueError(f'{args.data}: classes {classes} differ from {model.classes}')
            sets = {Path(args.data).name: data}
            if args.session:
                sets[Path(args.session).stem] = session_windows(
                    SkeletonSequence.load(args.session), classes, model, options.min_frames,
                    options.max_missing_fraction)
            cache[key] = sets
        models[path] = (model, cache[key])
        if len(models) == 1:
            reference, reference_options = model, options
    train_dir = args.train_data or reference.info.get('data', {}).get('root')
    if not train_dir:
        raise ValueError(f'{paths[0]} records no training data: give --train-data')
    train_classes, train_data, _ = _load(train_dir, reference_options,
                                         speed_variants(reference_options))
    if train_classes != list(reference.classes):
        raise ValueError(f'{train_dir}: classes {train_classes} differ from {reference.classes}')
    seed = reference_options.seed
    rows = compare(models, split_parts(train_data, seed)['train'], seed, args.timing_windows)
    kind = 'SYNTHETIC ' if info['synthetic'] else ''
    text = (f'{kind}windows, each model with its own timing; baselines fitted on the training '
            f'split of {train_dir} (seed {seed}); accuracy with its Wilson 95 % interval; ms: '
            'model only, batch 1, one thread, same process\n\n'
            + table(rows, list(next(iter(cache.values())))))
    print(text)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text + '\n')
        Path(args.out).with_suffix('.json').write_text(json.dumps(rows, indent=1) + '\n')
    return 0
