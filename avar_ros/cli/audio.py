"""`avar build-fasttext`, `avar classify-text`, `avar evaluate audio` and `avar bench audio`."""
import json
import os
import time
from pathlib import Path

from avar_ros.cli.main import command_group

DEFAULT_MODEL = os.environ.get('AVAR_FASTTEXT_MODEL', '')
# The alternative vector source of the evaluation: fastText on the WordNet text only, 50-d.
ALTERNATIVE = {'corpus': 'wordnet', 'dim': 50, 'file': 'avar_wordnet_50d.bin'}


def register(commands, bench) -> None:
    """Add the audio commands."""
    build = commands.add_parser('build-fasttext', help='train the offline fastText model (and '
                                                       'build the WordNet cues)')
    build.add_argument('--output', default=DEFAULT_MODEL,
                       help='model path (default: $AVAR_FASTTEXT_MODEL)')
    build.add_argument('--corpus', choices=('gcide+wordnet', 'wordnet'), default='gcide+wordnet')
    build.add_argument('--dim', type=int, default=100, help='vector dimension')
    build.add_argument('--threads', type=int, default=2,
                       help='training threads (1 = bit-reproducible, about twice as slow)')
    build.add_argument('--force', action='store_true', help='rebuild even when up to date')
    build.set_defaults(handler=build_fasttext)

    classify = commands.add_parser('classify-text', help='classify one utterance, show the steps')
    classify.add_argument('text')
    _classifier_arguments(classify)
    classify.set_defaults(handler=classify_text)

    evaluate = command_group(commands, 'evaluate', 'evaluations whose figures go into the README')
    parser = evaluate.add_parser('audio', help='audio classifier on generated (synthetic) lines')
    parser.add_argument('--models', nargs='+', default=None,
                        help='fastText models to compare (default: the offline model and a '
                             'WordNet-only 50-d model, built into the cache when missing)')
    parser.add_argument('--per-class', type=int, default=60, help='lines per class and split')
    parser.add_argument('--neutral-fraction', type=float, default=0.15)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--activities', default=None, help='activities YAML (default: config/)')
    parser.add_argument('--unlisted-per-class', type=int, default=30,
                        help='lines per class naming it by an unlisted verb, tool or object')
    parser.add_argument('--unlisted-min-similarity', type=float, default=None,
                        help='threshold of the unlisted-word table (default: fitted on the '
                             'train, tune and DEV lines; the node: config/audio_classifier.yaml)')
    parser.add_argument('--json', default=None, help='also write all figures to this file')
    parser.set_defaults(handler=evaluate_audio)

    parser = bench.add_parser('audio', help='audio latency per utterance and audio_node memory')
    parser.add_argument('--model', default=DEFAULT_MODEL, help='fastText model path')
    parser.add_argument('--utterances', type=int, default=500, help='utterances to classify')
    parser.add_argument('--node-utterances', type=int, default=100,
                        help='utterances sent to the installed audio_node over Fast DDS')
    parser.set_defaults(handler=bench_audio)


def _classifier_arguments(parser) -> None:
    parser.add_argument('--model', default=DEFAULT_MODEL, help='fastText model path')
    parser.add_argument('--activities', default=None, help='activities YAML (default: config/)')
    parser.add_argument('--temperature', type=float, default=None,
                        help='softmax temperature (default: the installed fusion model\'s, as '
                             'the audio node reads it)')
    parser.add_argument('--min-similarity', type=float, default=None,
                        help='rejection threshold (default: config/audio_classifier.yaml)')
    parser.add_argument('--no-light-verbs', action='store_true',
                        help='take the parse root as the thesis did')


def config_defaults() -> dict:
    """Return the parameters of config/audio_classifier.yaml (the node's defaults)."""
    import yaml
    from avar_ros.core.share import share_path
    path = share_path('config', 'audio_classifier.yaml')
    return yaml.safe_load(path.read_text())['/**/audio_classifier']['ros__parameters']


def build_fasttext(args) -> int:
    """Train (or keep) the fastText model, its compact 8-bit copy and the WordNet cues."""
    from avar_ros.core.activities import load_activities
    from avar_ros.core.audio.fasttext_model import TrainingParameters, build_model
    from avar_ros.core.audio.vectors import FastTextVectors
    from avar_ros.core.audio.wordnet import WordNetCues
    if not args.output:
        raise ValueError('no --output and $AVAR_FASTTEXT_MODEL is unset (source scripts/env.sh)')
    params = TrainingParameters(dim=args.dim, thread=args.threads)
    trained, sidecar = build_model(Path(args.output), params, args.corpus, args.force)
    state = 'trained' if trained else 'up to date'
    print(f"[fasttext] {args.output}: {state} ({sidecar['tokens']} tokens, "
          f"vocabulary {sidecar['vocabulary']}, {sidecar['train_seconds']} s to train)")
    print(f'[fasttext] compact 8-bit copy: {FastTextVectors(args.output).compact}')
    cues = WordNetCues.load(load_activities())
    print(f'[wordnet] cues for {list(cues.labels)} cached')
    return 0


def _make_classifier(args, model=None, resolve=None, extractor=None, synonyms=True, cues=None):
    from avar_ros.core.activities import load_activities
    from avar_ros.core.audio.classifier import AudioClassifier
    from avar_ros.core.audio.vectors import FastTextVectors
    from avar_ros.core.fusion.model import read_audio_temperature
    from avar_ros.core.share import share_path
    defaults = config_defaults()
    temperature = getattr(args, 'temperature', None)
    if temperature is None:
        temperature = read_audio_temperature(
            defaults['fusion_model_path'] or share_path('models', 'fusion_default.npz'))
    min_similarity = getattr(args, 'min_similarity', None)
    return AudioClassifier(
        FastTextVectors(model or args.model), load_activities(getattr(args, 'activities', None)),
        temperature=temperature,
        min_similarity=defaults['min_similarity'] if min_similarity is None else min_similarity,
        max_chars=defaults['max_chars'],
        resolve_light_verbs=(not args.no_light_verbs) if resolve is None else resolve,
        use_synonyms=synonyms, extractor=extractor, cues=cues)


def _node_cues(args):
    """Return the WordNet cues as the audio node uses them (config `wordnet_cues`), or None."""
    from avar_ros.core.activities import load_activities
    from avar_ros.core.audio.wordnet import WordNetCues
    if not config_defaults()['wordnet_cues']:
        return None
    return WordNetCues.load(load_activities(getattr(args, 'activities', None)))


def classify_text(args) -> int:
    """Print the extracted verb, the similarities and the probabilities of one utterance."""
    classifier = _make_classifier(args, cues=_node_cues(args))
    result = classifier.classify(args.text)
    print(f'verb: {result.verb}' + (f'  (no evidence: {result.reason})' if result.reason else '')
          + (f'  (decided by the tool / object: {result.cue})' if result.cue else ''))
    if result.notes:
        print(f"notes: {', '.join(result.notes)}")
    if result.prediction is None:
        print('answer: none (the node publishes nothing)')
        return 0
    print(f'{"label":>10} {"similarity":>10} {"probability":>11}')
    for label, p in zip(result.prediction.labels, result.prediction.probabilities):
        print(f'{label:>10} {result.similarities[label]:>10.3f} {p:>11.3f}')
    print(f'answer: {result.prediction.label} (confidence {result.prediction.confidence:.3f}, '
          f'temperature {classifier.temperature}, min_similarity {classifier.min_similarity})')
    return 0


def _alternative_model() -> Path:
    from avar_ros.core.audio.fasttext_model import TrainingParameters, build_model
    path = Path(os.environ.get('AVAR_CACHE', Path.home() / '.cache' / 'avar_ros'))
    path = path / 'fasttext' / ALTERNATIVE['file']
    build_model(path, TrainingParameters(dim=ALTERNATIVE['dim']), ALTERNATIVE['corpus'])
    return path


def evaluate_audio(args) -> int:
    """Fit the threshold on the 'train' lines, report every variant on the 'test' lines."""
    from avar_ros.core.activities import load_activities
    from avar_ros.core.audio import evaluation
    from avar_ros.core.audio.verbs import VerbExtractor
    from avar_ros.core.data.spoken_lines import utterance_set
    activities = load_activities(args.activities)
    labels = [a.label for a in activities]
    splits = {s: utterance_set(activities, args.seed + i, args.per_class, args.neutral_fraction, s)
              for i, s in enumerate(('train', 'test'))}
    models = args.models or [DEFAULT_MODEL, str(_alternative_model())]
    args.no_light_verbs = False
    print('Audio classifier on generated spoken lines (synthetic; not real speech). '
          f"{len(splits['test'])} test lines from templates disjoint from the "
          f"{len(splits['train'])} train lines the threshold and temperature were fitted on.")
    print('| vectors | light verbs | synonyms | min_similarity | T | accuracy | '
          'accuracy of accepted | false rejection | neutral rejection | overall |\n'
          + '|---' * 10 + '|')
    report = []
    for resolve in (True, False):
        extractor = VerbExtractor(resolve)
        for synonyms in (True, False):
            for model in models:
                classifier = _make_classifier(args, model, resolve, extractor, synonyms)
                train = evaluation.score(classifier, splits['train'])
                test = evaluation.score(classifier, splits['test'])
                threshold = evaluation.fit_min_similarity(train, labels)
                temperature = evaluation.fit_temperature(train, labels)
                m = evaluation.metrics(test, labels, threshold)
                m.update(model=model, light_verbs=resolve, synonyms=synonyms,
                         temperature=temperature)
                report.append(m)
                print(f"| {Path(model).name} | {'on' if resolve else 'off'} | "
                      f"{'on' if synonyms else 'off'} | {threshold:.2f} | {temperature:.3f} | "
                      f"{m['accuracy']:.1%} | {m['accepted_accuracy']:.1%} | "
                      f"{m['false_rejection']:.1%} | {m['neutral_rejection']:.1%} | "
                      f"{m['overall']:.1%} |")
    best = report[0]
    print(f'\nConfusion matrix, {Path(best["model"]).name}, light verbs and synonyms on, '
          'test lines (rows: truth, columns: answer)\n')
    print('| truth \\ answer | ' + ' | '.join(best['columns']) + ' |')
    print('|---' * (len(best['columns']) + 1) + '|')
    for row, counts in zip(best['rows'], best['confusion']):
        print(f'| {row} | ' + ' | '.join(str(n) for n in counts) + ' |')
    report.extend(_evaluate_unlisted(args, activities, splits, models[0]))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + '\n')
    return 0


def _evaluate_unlisted(args, activities, splits, model):
    """Print the table of lines naming an activity by an unlisted verb, tool or object."""
    from avar_ros.core.audio import evaluation, line_banks
    from avar_ros.core.audio.verbs import VerbExtractor
    from avar_ros.core.audio.wordnet import WordNetCues
    from avar_ros.core.data.spoken_lines import unlisted_set
    labels = [a.label for a in activities]
    known = set(labels)

    def bank(lines, neutral):
        return [(t, k) for t, k in lines if k in known] + [(t, None) for t in neutral]
    banks = {
        'tune': unlisted_set(activities, args.seed + 2, args.unlisted_per_class, 'tune'),
        'dev': bank(line_banks.DEV, line_banks.DEV_NEUTRAL),
        'dev2': bank(line_banks.DEV2, line_banks.DEV2_NEUTRAL),
        'dev3': bank((), line_banks.DEV3_NEUTRAL),
        'dev4': bank(line_banks.DEV4, line_banks.DEV4_NEUTRAL),
        'dev5': bank(line_banks.DEV5, line_banks.DEV5_NEUTRAL),
        'dev6': bank(line_banks.DEV6, line_banks.DEV6_NEUTRAL),
        'dev7': bank(line_banks.DEV7, line_banks.DEV7_NEUTRAL),
        'dev8': bank((), line_banks.DEV8_NEUTRAL),
        'report': unlisted_set(activities, args.seed + 3, args.unlisted_per_class, 'report'),
        'fresh': bank(line_banks.FRESH, line_banks.FRESH_NEUTRAL),
        'kitchen': bank(line_banks.KITCHEN, line_banks.KITCHEN_NEUTRAL),
    }
    for i in range(1, 19):
        banks[f'hold{i}'] = bank(getattr(line_banks, f'HOLD{i}'),
                                 getattr(line_banks, f'HOLD{i}_NEUTRAL'))
    banks['hold19'] = bank((), line_banks.HOLD19_NEUTRAL)
    held_back = ('report',) + tuple(f'hold{i}' for i in range(9, 20))
    tuned = tuple(name for name in banks if name not in held_back)
    print(f'\nVerbs no list names ({Path(model).name}, light verbs and synonyms on; synthetic '
          "lines, not real speech). Tuned on: the generated 'tune' bank and the hand-written "
          "DEV, DEV2, DEV4 to DEV7, FRESH, KITCHEN and HOLD1 to HOLD8 lines, and the neutral "
          "DEV3 (other kitchen work: 'I'm frying the onions') and DEV8 lines; min_similarity "
          "is fitted on them + the train lines. Not tuned on: the generated 'report' bank "
          "(words and templates disjoint from 'tune'), the hand-written HOLD9 to HOLD18 lines "
          'and the neutral HOLD19 lines (read only as totals). Listed and neutral: the test '
          'lines above; neutral rejection of the hand-written banks: their neutral lines. '
          '[95 % Wilson interval]\n')
    hand_written = [name for name in banks if name not in ('tune', 'report')]
    activity = [name for name, lines in banks.items() if any(label for _, label in lines)]
    print('| WordNet cues | min_similarity | '
          + ' | '.join(name.upper() + ('' if name in held_back else ' (tuned on)')
                       for name in activity)
          + ' | listed verbs and forms | neutral rejection | '
          + ' | '.join(f'{name.upper()} neutral rejection' for name in hand_written)
          + ' |\n' + '|---' * (len(activity) + 4 + len(hand_written)) + '|')
    extractor, out = VerbExtractor(True), []
    for cues in (None, WordNetCues.load(activities)):
        classifier = _make_classifier(args, model, True, extractor, True, cues)
        scored = {name: evaluation.score(classifier, lines) for name, lines in banks.items()}
        threshold = args.unlisted_min_similarity
        if threshold is None:
            threshold = evaluation.fit_min_similarity(
                evaluation.score(classifier, splits['train'])
                + [item for name in tuned for item in scored[name]], labels)
        m = {name: evaluation.metrics(s, labels, threshold) for name, s in scored.items()}
        listed = evaluation.metrics(evaluation.score(classifier, splits['test']), labels,
                                    threshold)
        row = {'model': model, 'wordnet_cues': cues is not None, 'min_similarity': threshold,
               'listed_accuracy': listed['accuracy'],
               'neutral_rejection': listed['neutral_rejection']}
        row.update({f'{name}_neutral_rejection': m[name]['neutral_rejection']
                    for name in hand_written})
        row.update({f'{name}_accuracy': m[name]['accuracy'] for name in activity})
        row.update({f'{name}_lines': m[name]['n_activity'] for name in activity})
        out.append(row)
        cells = [evaluation.share(m[name]['accuracy'], m[name]['n_activity'])
                 for name in activity]
        print(f"| {'on' if cues else 'off'} | {threshold:.2f} | " + ' | '.join(cells) + ' | '
              + evaluation.share(listed['accuracy'], listed['n_activity']) + ' | '
              + evaluation.share(listed['neutral_rejection'], listed['n_neutral']) + ' | '
              + ' | '.join(evaluation.share(m[name]['neutral_rejection'], m[name]['n_neutral'])
                           for name in hand_written) + ' |')
    return out


def bench_audio(args) -> int:
    """Per-utterance latency of the core, then the installed audio_node's latency and memory."""
    import numpy as np

    from avar_ros.core.activities import load_activities
    from avar_ros.core.data.spoken_lines import utterance_set
    args.no_light_verbs = False
    start = time.perf_counter()
    classifier = _make_classifier(args, cues=_node_cues(args))
    load_s = time.perf_counter() - start
    items = utterance_set(load_activities(), 7, max(args.utterances // 7, 1), 0.15, 'any')
    times = []
    for text, _ in items[:args.utterances]:
        t0 = time.perf_counter()
        classifier.classify(text)
        times.append(time.perf_counter() - t0)
    ms = np.asarray(times) * 1e3
    print(f'core (parse + vector + classify), {len(ms)} generated utterances: median '
          f'{np.median(ms):.2f} ms, p99 {np.percentile(ms, 99):.2f} ms, max {ms.max():.2f} ms '
          f'(model + spaCy load {load_s:.1f} s)')
    texts = [t for t, _ in items[:args.node_utterances]]
    expected = sum(classifier.classify(t).prediction is not None for t in texts)
    node = _bench_node(args.model, texts)
    print(f"audio_node over Fast DDS, {node['sent']} transcripts: received {node['received']} "
          f'answers ({expected} expected: a transcript that names no verb gets none), '
          f"send-to-receive median {node['median_ms']:.2f} ms, p99 {node['p99_ms']:.2f} ms; "
          f"resident memory (VmRSS) idle {node['rss_idle_mb']:.0f} MB, "
          f"after the run {node['rss_mb']:.0f} MB")
    return 0


def _bench_node(model, texts):
    import numpy as np
    import rclpy

    from avar_msgs.msg import ActivityProbabilities, Transcript
    from avar_ros.cli.processes import resident_mb, start_node, stop_node
    from avar_ros.ros import qos, topics
    from avar_ros.core.stamps import NS_PER_S
    from avar_ros.ros.conversions import ns_to_stamp

    process = start_node('audio_node', ['-p', f'model_path:={model}'])
    rclpy.init()
    node = rclpy.create_node('bench_audio')
    received = {}
    node.create_subscription(
        ActivityProbabilities, topics.AUDIO_PROBABILITIES,
        lambda m: received.setdefault(m.header.stamp.sec, time.perf_counter()), qos.RESULTS)
    publisher = node.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
    sent = {}
    try:
        deadline = time.monotonic() + 60
        while (publisher.get_subscription_count() == 0
               or node.count_publishers(topics.AUDIO_PROBABILITIES) == 0):
            if time.monotonic() > deadline or process.poll() is not None:
                raise RuntimeError('audio_node did not come up within 60 s')
            rclpy.spin_once(node, timeout_sec=0.1)
        rss_idle = resident_mb(process.pid)
        for i, text in enumerate(texts):
            msg = Transcript(text=text, confidence=1.0, start=ns_to_stamp((1000 + i) * NS_PER_S))
            msg.header.stamp = ns_to_stamp((1000 + i) * NS_PER_S + NS_PER_S // 2)
            sent[1000 + i] = time.perf_counter()
            publisher.publish(msg)
            end = time.monotonic() + 0.05  # 20 utterances/s, far above speech rates
            while time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.01)
        end = time.monotonic() + 3
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        rss = resident_mb(process.pid)
    finally:
        node.destroy_node()
        rclpy.shutdown()
        stop_node(process)
    latency = np.array([received[k] - sent[k] for k in received if k in sent]) * 1e3
    return {'sent': len(sent), 'received': len(latency),
            'median_ms': float(np.median(latency)) if len(latency) else float('nan'),
            'p99_ms': float(np.percentile(latency, 99)) if len(latency) else float('nan'),
            'rss_idle_mb': rss_idle, 'rss_mb': rss}
