"""`avar plot`: the picture of a session, and the activity log `avar demo --activities` writes.

The log is JSON lines, stamps as int nanoseconds: one `session` line (the recording, the stamp
its first frame was replayed at, the replay rate), then one `activity` line per /avar/activity
and one `audio` line per /avar/audio/probabilities.
"""
import json
from pathlib import Path
from typing import Dict, List

import numpy as np

from avar_ros.core.stamps import NS_PER_S, seconds_to_ns


def register(commands, bench) -> None:
    """Add `avar plot`."""
    parser = commands.add_parser('plot', help='draw a session timeline (PNG): ground truth, '
                                              'vision and fused answers, utterances')
    parser.add_argument('recording', help='the replayed recording (.npz, .mcap, OpenPose dir; '
                                          'a bare name is looked up in share/avar_ros/data)')
    parser.add_argument('--activities', default='',
                        help='activity log of a run (`avar demo --activities LOG`)')
    parser.add_argument('-o', '--output', default='session.png', help='PNG to write')
    parser.set_defaults(handler=run_plot)


def activity_log(run, recording: str, rate: float) -> List[dict]:
    """Return the log entries of a pipeline run (`avar_ros.cli.pipeline.Run`)."""
    from avar_ros.ros.conversions import stamp_to_ns
    first = min(run.truth_stamps or run.raw or [0])
    entries = [{'kind': 'session', 'recording': str(recording), 'origin_ns': int(first),
                'rate': float(rate)}]
    for _, msg in run.activities:
        entries.append({
            'kind': 'activity', 'stamp_ns': stamp_to_ns(msg.header.stamp),
            'window_start_ns': stamp_to_ns(msg.vision.window_start), 'label': msg.label,
            'confidence': float(msg.confidence), 'vision_label': msg.vision.label,
            'vision_confidence': float(msg.vision.confidence), 'used_audio': bool(msg.used_audio),
            'audio_stamp_ns': stamp_to_ns(msg.audio.header.stamp) if msg.used_audio else None})
    for end, (start, label, confidence) in sorted(run.audio_answers.items()):
        entries.append({'kind': 'audio', 'stamp_ns': end, 'start_ns': start, 'label': label,
                        'confidence': confidence})
    return entries


def write_log(path, entries: List[dict]) -> None:
    """Write log entries as JSON lines."""
    Path(path).write_text(''.join(json.dumps(e) + '\n' for e in entries))


def read_log(path) -> List[dict]:
    """Read a log written by `write_log`.

    Raises:
        ValueError: a line is not JSON, or the log has no session line first.
    """
    entries = []
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        if line.strip():
            try:
                entries.append(json.loads(line))
            except json.JSONDecodeError as err:
                raise ValueError(f'{path}:{number}: not a JSON line ({err})') from None
    if not entries or entries[0].get('kind') != 'session':
        raise ValueError(f'{path}: an activity log starts with a session line')
    return entries


def session_figure(sequence, entries: List[dict], output, title: str) -> Dict[str, int]:
    """Draw `sequence` (a SkeletonSequence) with the answers of `entries`; return counts drawn."""
    from avar_ros.core.activities import load_activities
    from avar_ros.core.visualization.timeline import Answer, draw_timeline, SpokenLine
    t0 = float(sequence.stamps[0])
    session = entries[0] if entries else {'origin_ns': 0, 'rate': 1.0}
    origin, rate = int(session['origin_ns']), float(session['rate'])

    def seconds(ns):  # a replayed stamp -> seconds on the recording's clock
        return (ns - origin) / NS_PER_S * rate

    answers = [Answer(seconds(e['window_start_ns']), seconds(e['stamp_ns']), e['label'],
                      e['confidence'], e['vision_label'], e['vision_confidence'], e['used_audio'])
               for e in entries if e['kind'] == 'activity']
    fused = {e['audio_stamp_ns'] for e in entries if e['kind'] == 'activity' and e['used_audio']}
    audio = {e['stamp_ns']: e['label'] for e in entries if e['kind'] == 'audio'}
    lines = []
    for u in sequence.utterances:
        # sensor_sim stamps an utterance end exactly so: the same integer, found again
        end = origin + seconds_to_ns(max(u.end - t0, 0.0) / rate)
        lines.append(SpokenLine(u.start - t0, u.end - t0, u.text, audio.get(end), end in fused))
    classes = [c.label for c in load_activities()]
    draw_timeline(output, np.asarray(sequence.stamps) - t0, sequence.labels, classes, answers,
                  lines, title)
    return {'answers': len(answers), 'utterances': len(lines),
            'fused_utterances': sum(line.fused for line in lines)}


def run_plot(args) -> int:
    """Draw the recording, with the answers of --activities when given."""
    from avar_ros.core.data.readers import load_recording
    from avar_ros.nodes.sensor_sim_node import find_recording
    sequence = load_recording(find_recording(args.recording))
    entries = read_log(args.activities) if args.activities else []
    source = Path(args.activities).name if args.activities else 'no answers'
    counts = session_figure(sequence, entries, args.output,
                            f'{Path(args.recording).name} ({source})')
    print(f'{args.output}: {counts["answers"]} answers, {counts["utterances"]} utterances '
          f'({counts["fused_utterances"]} fused)')
    return 0
