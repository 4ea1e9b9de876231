"""`avar transcribe FILE.wav` and `avar evaluate speech` (espeak-ng lines in noise)."""
import json
import time
from pathlib import Path

from avar_ros.cli.main import command_group

CHUNK = 0.05  # s of audio per AudioChunk, as the simulator sends them


def register(commands, bench) -> None:
    """Add the speech commands."""
    parser = commands.add_parser('transcribe', help='print the utterances of a WAV file')
    parser.add_argument('wav', help='16-bit PCM WAV file (any rate 8-48 kHz, any channels)')
    _recogniser_arguments(parser)
    parser.set_defaults(handler=transcribe)

    evaluate = command_group(commands, 'evaluate', 'evaluations whose figures go into the README')
    parser = evaluate.add_parser('speech', help='speech_node chain on espeak-ng lines in noise '
                                                '(synthetic voices)')
    parser.add_argument('--per-class', type=int, default=5, help='lines per activity')
    parser.add_argument('--neutral-fraction', type=float, default=0.2)
    parser.add_argument('--snr', default='20,15,10', help='noise levels, dB SNR')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--split', choices=('train', 'test'), default='test',
                        help="'test' = the reported lines; 'train' = the lines to tune on")
    parser.add_argument('--variants', action='store_true',
                        help='also no rescoring, best hypothesis only, no slot rewrites, no '
                             'decode at another speed, greedy, no prompt, 30 s window and no '
                             'denoising at 15 dB (the choice)')
    parser.add_argument('--latency-lines', type=int, default=12,
                        help='lines spoken in real time to the installed speech_node (0 = skip)')
    parser.add_argument('--json', default=None, help='also write all figures to this file')
    _recogniser_arguments(parser)
    parser.set_defaults(handler=evaluate_speech)


def _recogniser_arguments(parser) -> None:
    from avar_ros.core.speech.recogniser import (
        HYPOTHESES, NBEST_MARGIN, RESCORE_MARGIN, REWRITE_MIN_CONFIDENCE, SECOND_LOOK_SPEED,
        SLOT_CANDIDATES)
    parser.add_argument('--beam', type=int, default=5, help='beam width (1 = greedy)')
    parser.add_argument('--prompt', default=None,
                        help="decoder prompt (default: built from the activities; '' = none)")
    parser.add_argument('--activities', default=None, help='activities YAML (default: config/)')
    parser.add_argument('--threads', type=int, default=2, help='decoder CPU threads')
    parser.add_argument('--context-pad', type=float, default=1.0,
                        help="s the encoder sees after an utterance (0 = Whisper's 30 s window)")
    parser.add_argument('--denoise', type=float, default=1.0,
                        help='spectral noise subtraction factor (0 = off)')
    parser.add_argument('--rescore-margin', type=float, default=RESCORE_MARGIN,
                        help='rewrites with an activity verb kept within this log-probability '
                             'of the transcript, nats (0 = no rescoring)')
    parser.add_argument('--hypotheses', type=int, default=HYPOTHESES,
                        help='beam hypotheses looked at for one naming an activity (1 = the best)')
    parser.add_argument('--nbest-margin', type=float, default=NBEST_MARGIN,
                        help='such a hypothesis is taken within this total log-probability of '
                             'the best, nats')
    parser.add_argument('--slot-candidates', type=int, default=SLOT_CANDIDATES,
                        help='activity words rescoring tries per verb slot (0 = none)')
    parser.add_argument('--rewrite-min-confidence', type=float, default=REWRITE_MIN_CONFIDENCE,
                        help='a rewrite less confident than this is not taken')
    parser.add_argument('--second-look-speed', type=float, default=SECOND_LOOK_SPEED,
                        help='rescoring also decodes the utterance played this fast (0 = not)')


def _recogniser(args, beam=None, prompt=None, context_pad=None, denoise=None, margin=None,
                hypotheses=None, slots=None, speed=None):
    from avar_ros.core.activities import load_activities
    from avar_ros.core.speech.recogniser import build_prompt, WhisperRecogniser
    words = [(a.verb, a.synonyms) for a in load_activities(args.activities)]
    if prompt is None:
        prompt = args.prompt if args.prompt is not None else build_prompt(words)
    return WhisperRecogniser(beam_size=beam or args.beam, threads=args.threads, prompt=prompt,
                             context_pad=args.context_pad if context_pad is None else context_pad,
                             denoise=args.denoise if denoise is None else denoise, words=words,
                             rescore_margin=args.rescore_margin if margin is None else margin,
                             hypotheses=args.hypotheses if hypotheses is None else hypotheses,
                             nbest_margin=args.nbest_margin,
                             slot_candidates=args.slot_candidates if slots is None else slots,
                             rewrite_min_confidence=args.rewrite_min_confidence,
                             second_look_speed=args.second_look_speed if speed is None else speed)


def decode_samples(recogniser, samples, rate: int, channels: int = 1):
    """Run the streaming transcriber over a whole recording; return its transcriptions."""
    from avar_ros.core.speech.transcriber import StreamingTranscriber
    out = []
    transcriber = StreamingTranscriber(recogniser, out.append, threaded=False)
    step = int(CHUNK * rate) * channels
    for begin in range(0, len(samples), step):
        offset = begin // channels * 1_000_000_000 // rate
        transcriber.push(samples[begin:begin + step], channels, rate, offset)
    transcriber.flush()
    return out


def transcribe(args) -> int:
    """Print each utterance of the WAV file: start and end (s), confidence, text."""
    from avar_ros.core.speech.audio import read_wav
    samples, rate, channels = read_wav(args.wav)
    recogniser = _recogniser(args)
    results = decode_samples(recogniser, samples, rate, channels)
    print(f'{Path(args.wav).name}: {len(samples) / channels / rate:.2f} s at {rate} Hz, '
          f'{channels} channel(s), {len(results)} utterance(s)')
    for r in results:
        print(f'{r.start_ns / 1e9:8.2f} {r.end_ns / 1e9:8.2f}  {r.confidence:.2f}  {r.text}')
    return 0


def _lines(args):
    from avar_ros.core.activities import load_activities
    from avar_ros.core.data.spoken_lines import utterance_set
    activities = load_activities(args.activities)
    seed = args.seed + (0 if args.split == 'test' else 1000)
    return utterance_set(activities, seed, args.per_class, args.neutral_fraction, args.split)


def _score(recogniser, classifier, lines, snr, seed, activities):
    """Decode every line in noise; return WER, activity accuracy, neutral rejection, details."""
    import numpy as np

    from avar_ros.core.audio import evaluation
    from avar_ros.core.speech.evaluation import names_activity, spoken_clip, word_error_rate
    from avar_ros.core.speech.synthesis import VOICES
    rng = np.random.default_rng(seed)
    heard, confidence, decode = [], [], []
    for i, (text, _) in enumerate(lines):
        clip = spoken_clip(text, VOICES[i % len(VOICES)], snr, rng)
        t0 = time.perf_counter()
        results = decode_samples(recogniser, clip.samples, clip.rate)
        decode.append(time.perf_counter() - t0)
        heard.append(' '.join(r.text for r in results))
        confidence.append([round(r.confidence, 4) for r in results])
    scored = evaluation.score(classifier, [(h, label) for h, (_, label) in zip(heard, lines)])
    m = evaluation.metrics(scored, classifier.labels, classifier.min_similarity)
    activity = [i for i, (_, label) in enumerate(lines) if label is not None]
    by_label = {a.label: a for a in activities}
    word_heard = sum(names_activity(heard[i], by_label[lines[i][1]]) for i in activity)
    return {'snr_db': snr, 'lines': len(lines), 'activity_lines': len(activity),
            'neutral_lines': len(lines) - len(activity),
            'wer': word_error_rate([t for t, _ in lines], heard),
            'accuracy': m['accuracy'], 'neutral_rejection': m['neutral_rejection'],
            'word_heard': word_heard / max(len(activity), 1),
            'decode_s_median': float(np.median(decode)),
            'heard': [{'said': t, 'heard': h, 'label': label, 'confidence': c}
                      for (t, label), h, c in zip(lines, heard, confidence)]}


def evaluate_speech(args) -> int:
    """WER and speech->activity accuracy per SNR, the decoder variants, node latency + memory."""
    import os

    from avar_ros.cli.audio import _make_classifier, _node_cues
    from avar_ros.core.activities import load_activities
    activities = load_activities(args.activities)
    lines = _lines(args)
    args.model, args.no_light_verbs = '', False
    classifier = _make_classifier(args, model=os.environ.get('AVAR_FASTTEXT_MODEL'),
                                  cues=_node_cues(args))
    text_only = _text_accuracy(classifier, lines)
    print(f'Speech chain on espeak-ng lines (SYNTHETIC voices, 4 voices/speeds, white noise), '
          f"{len(lines)} lines of the '{args.split}' template half "
          f"({'reported' if args.split == 'test' else 'tuning'} lines; the prompt lists only the "
          f'class verbs and synonyms; no line was used to build it). Classifier on the true text: '
          f"accuracy {text_only['accuracy']:.1%}, neutral rejected "
          f"{text_only['neutral_rejection']:.1%}.")
    print('| decoder | SNR | lines | WER | activity word heard | speech->activity | '
          'neutral rejected | decode per line (median) |\n|---|---|---|---|---|---|---|---|')
    report = {'split': args.split, 'text_only': text_only, 'rows': []}
    recogniser = _recogniser(args)
    window = f'{args.context_pad:g} s pad' if args.context_pad else '30 s window'
    decoder = f"beam {args.beam} + prompt, {window}"
    if args.hypotheses > 1 and args.beam > 1:
        decoder += f', {min(args.hypotheses, args.beam)}-best {args.nbest_margin:g}'
    rescoring = f", rescoring {args.rescore_margin:g}" if args.rescore_margin else ''
    if args.rescore_margin and args.slot_candidates:
        rescoring += f' + {args.slot_candidates} per slot'
    if args.rescore_margin and args.second_look_speed:
        rescoring += f' + speed {args.second_look_speed:g}'
    variants = [(decoder + rescoring, recogniser, s) for s in _snrs(args)]
    if args.variants:
        variants += [(f'{decoder}, no rescoring', _recogniser(args, margin=0.0), 15.0),
                     (f'beam {args.beam} + prompt, {window}, best hypothesis only{rescoring}',
                      _recogniser(args, hypotheses=1), 15.0),
                     (f'{decoder}, rescoring {args.rescore_margin:g} without slots',
                      _recogniser(args, slots=0), 15.0),
                     (f'{decoder}{rescoring}, no decode at another speed',
                      _recogniser(args, speed=0.0), 15.0),
                     (f'greedy + prompt, {window}{rescoring}', _recogniser(args, beam=1), 15.0),
                     (f'beam {args.beam}, no prompt, {window}{rescoring}',
                      _recogniser(args, prompt=''), 15.0),
                     (f'beam {args.beam} + prompt, 30 s window (no rescoring)',
                      _recogniser(args, context_pad=0.0), 15.0),
                     (f'{decoder}{rescoring}, no denoising', _recogniser(args, denoise=0.0),
                      15.0)]
    for name, rec, snr in variants:
        row = _score(rec, classifier, lines, snr, args.seed + int(snr), activities)
        row['decoder'] = name
        row['rescored'], row['nbest_picked'] = rec.rescored, rec.nbest_picked
        rec.rescored = rec.nbest_picked = 0
        report['rows'].append(row)
        print(f"| {name} | {snr:g} dB | {row['lines']} | {row['wer']:.1%} | "
              f"{_share(row['word_heard'], row['activity_lines'])} | "
              f"{_share(row['accuracy'], row['activity_lines'])} | "
              f"{_share(row['neutral_rejection'], row['neutral_lines'])} | "
              f"{row['decode_s_median'] * 1e3:.0f} ms |", flush=True)
    if args.latency_lines:
        report['node'] = node_latency(lines[:args.latency_lines], 15.0, args.seed)
        n = report['node']
        print(f"\nspeech_node over Fast DDS, {n['lines']} lines at 15 dB in real time "
              f"({CHUNK * 1e3:.0f} ms chunks, 16 kHz): {n['transcripts']} transcripts; end of "
              f"speech -> transcript median {n['latency_ms_median']:.0f} ms, max "
              f"{n['latency_ms_max']:.0f} ms; |start error| median {n['start_error_ms']:.0f} ms, "
              f"|end error| median {n['end_error_ms']:.0f} ms; resident memory "
              f"{n['rss_mb']:.0f} MB")
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + '\n')
    return 0


def _share(p: float, n: int) -> str:
    """A share with its 95 % Wilson interval over `n` lines: '71.4 % [54.9, 83.7]'."""
    z = 1.96
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / (1 + z * z / n)
    return f'{p:.1%} [{100 * (centre - half):.1f}, {100 * (centre + half):.1f}]'


def _snrs(args):
    return [float(s) for s in args.snr.split(',') if s]


def _text_accuracy(classifier, lines):
    from avar_ros.core.audio import evaluation
    m = evaluation.metrics(evaluation.score(classifier, lines), classifier.labels,
                           classifier.min_similarity)
    return {'accuracy': m['accuracy'], 'neutral_rejection': m['neutral_rejection']}


def node_latency(lines, snr: float, seed: int) -> dict:
    """Speak `lines` in real time to the installed speech_node; latency, stamp errors, memory."""
    import numpy as np
    import rclpy

    from avar_msgs.msg import AudioChunk, Transcript
    from avar_ros.cli.processes import resident_mb, start_node, stop_node
    from avar_ros.core.share import share_path
    from avar_ros.core.speech.evaluation import spoken_clip
    from avar_ros.core.speech.synthesis import VOICES
    from avar_ros.ros import qos, topics

    rng = np.random.default_rng(seed)
    clips = [spoken_clip(t, VOICES[i % len(VOICES)], snr, rng) for i, (t, _) in enumerate(lines)]
    process = start_node('speech_node', ['--params-file',
                                         str(share_path('config', 'speech_recognizer.yaml'))])
    rclpy.init()
    node = rclpy.create_node('evaluate_speech')
    received = []
    node.create_subscription(Transcript, topics.SPEECH_TRANSCRIPT,
                             lambda m: received.append((time.monotonic(), m)), qos.RESULTS)
    publisher = node.create_publisher(AudioChunk, topics.AUDIO, qos.RESULTS)
    spans, stamp0 = [], 1_000 * 1_000_000_000
    try:
        deadline = time.monotonic() + 60
        while publisher.get_subscription_count() == 0:
            if time.monotonic() > deadline or process.poll() is not None:
                raise RuntimeError('speech_node did not come up within 60 s')
            rclpy.spin_once(node, timeout_sec=0.1)
        samples = np.concatenate([c.samples for c in clips])
        offset = 0
        for c in clips:
            spans.append((offset / c.rate + c.speech_start, offset / c.rate + c.speech_end))
            offset += len(c.samples)
        step, rate = int(CHUNK * 16000), 16000
        t0 = time.monotonic()
        for k, begin in enumerate(range(0, len(samples), step)):
            msg = AudioChunk(sample_rate=rate, channels=1,
                             samples=samples[begin:begin + step].tolist())
            ns = stamp0 + begin * 1_000_000_000 // rate
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
            due = t0 + (begin + step) / rate  # a chunk leaves once its last sample is captured
            while time.monotonic() < due:
                rclpy.spin_once(node, timeout_sec=max(due - time.monotonic(), 0.0))
            publisher.publish(msg)
        end = time.monotonic() + 5
        while time.monotonic() < end and len(received) < len(lines):
            rclpy.spin_once(node, timeout_sec=0.05)
        rss = resident_mb(process.pid)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop_node(process)
    latency, start_err, end_err = [], [], []
    for arrival, m in received:
        start = (m.start.sec * 1_000_000_000 + m.start.nanosec - stamp0) / 1e9
        stop = (m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec - stamp0) / 1e9
        line = int(np.argmin([abs(s - start) for s, _ in spans]))
        latency.append(arrival - (t0 + spans[line][1]))
        start_err.append(abs(start - spans[line][0]))
        end_err.append(abs(stop - spans[line][1]))
    ms = np.asarray(latency) * 1e3
    return {'lines': len(lines), 'transcripts': len(received),
            'latency_ms_median': float(np.median(ms)) if len(ms) else float('nan'),
            'latency_ms_max': float(ms.max()) if len(ms) else float('nan'),
            'start_error_ms': float(np.median(start_err) * 1e3) if start_err else float('nan'),
            'end_error_ms': float(np.median(end_err) * 1e3) if end_err else float('nan'),
            'rss_mb': rss}
