"""`avar demo` (the main job) and `avar bench pipeline`: the whole pipeline over Fast DDS."""
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List

import numpy as np

from avar_ros.core.share import share_path
from avar_ros.nodes import PIPELINE, SIMULATOR, SPEECH


def register(commands, bench) -> None:
    """Add `avar demo` and `avar bench pipeline`."""
    demo = commands.add_parser(
        'demo', help='main job: replay the bundled synthetic session through the whole pipeline')
    demo.add_argument('--recording', default='',
                      help='recording to replay (default: the bundled synthetic demo session)')
    demo.add_argument('--rate', type=float, default=1.0, help='replay speed factor')
    demo.add_argument('--all-in-one', action='store_true',
                      help='run the pipeline nodes in one process (avar_all_node)')
    demo.add_argument('--figure', default='', help='write the session timeline to this PNG')
    demo.add_argument('--activities', default='',
                      help='write the activity log (JSON lines) that `avar plot` reads')
    demo.add_argument('--namespace', default='',
                      help='run the pipeline in this namespace (e.g. left: /left/avar/activity)')
    demo.add_argument('--sim-time', action='store_true',
                      help='run the nodes on /clock, published by sensor_sim (use_sim_time)')
    demo.add_argument('--speech', choices=('text', 'audio'), default='text',
                      help="'audio': the spoken lines as espeak-ng audio on /audio, heard by "
                           "speech_node; 'text': the recording's transcripts")
    demo.set_defaults(handler=run_demo)
    parser = bench.add_parser('pipeline', help='end-to-end latency per hop and the fastest '
                                               'lossless replay rate')
    parser.add_argument('--recording', default='', help='default: the bundled demo session')
    parser.add_argument('--rates', default='1,2,4,8', help='replay rates to try, increasing')
    parser.add_argument('--all-in-one', action='store_true',
                        help='the four nodes in one process (avar_all_node)')
    parser.set_defaults(handler=bench_pipeline)


@dataclass
class Run:
    """What a probe saw on every topic of one pipeline run.

    The tables map a message's stamp (int ns) to its receive time (wall clock, float seconds).
    """

    raw: Dict[int, float] = field(default_factory=dict)
    refined: Dict[int, float] = field(default_factory=dict)
    vision: Dict[int, float] = field(default_factory=dict)
    markers: Dict[int, float] = field(default_factory=dict)  # stamp of the marker arrays
    transcripts: Dict[int, float] = field(default_factory=dict)  # utterance end
    activities: List[tuple] = field(default_factory=list)  # (receive time, Activity)
    audio: int = 0
    audio_answers: Dict[int, tuple] = field(default_factory=dict)  # end: (start, label, conf)
    truth_stamps: List[int] = field(default_factory=list)
    truth_labels: List[str] = field(default_factory=list)
    diagnostics: Dict[str, Dict[str, str]] = field(default_factory=dict)
    levels: Dict[str, bytes] = field(default_factory=dict)  # last diagnostic level per node
    heard: List[str] = field(default_factory=list)  # transcript texts (--speech audio)


def node_ros_args(namespace: str = '', sim_time: bool = False) -> List[str]:
    """--ros-args that put a node into `namespace` and onto /clock when `sim_time`."""
    return ((['-r', f'__ns:=/{namespace.strip("/")}'] if namespace.strip('/') else [])
            + (['-p', 'use_sim_time:=true'] if sim_time else []))


def run_pipeline(recording: str, rate: float, on_activity=None, all_in_one=False,
                 namespace: str = '', sim_time: bool = False, sim_args=(),
                 stop_when=None, speech='text') -> Run:
    """Start the nodes and sensor_sim as processes, replay `recording`, return what was seen.

    `namespace` moves every node (and the probe) there; `sim_time` runs the nodes on the /clock
    that sensor_sim then publishes; `sim_args` are more --ros-args for sensor_sim;
    `stop_when(run)` true ends the replay early (a looped one, say); `speech` 'audio' speaks the
    lines onto /audio for speech_node instead of publishing the recording's transcripts.
    """
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from avar_msgs.msg import Activity, ActivityProbabilities, GroundTruth, SkeletonArray
    from avar_msgs.msg import SkeletonStamped, Transcript
    from visualization_msgs.msg import MarkerArray
    from avar_ros.cli.processes import start_node, stop_node
    from avar_ros.ros import qos, topics
    from avar_ros.ros.conversions import stamp_to_ns
    from diagnostic_msgs.msg import DiagnosticArray

    config = share_path('config')
    logs = Path(tempfile.mkdtemp(prefix='avar_run_'))
    extra = node_ros_args(namespace, sim_time)
    nodes = [('avar_all_node', [a for _, yaml in PIPELINE
                                for a in ('--params-file', str(config / yaml))] + extra)] \
        if all_in_one else [(exe, ['--params-file', str(config / yaml)] + extra)
                            for exe, yaml in PIPELINE]
    nodes += [(SPEECH[0], ['--params-file', str(config / SPEECH[1])] + extra)] \
        if speech == 'audio' else []
    processes = {exe: start_node(exe, args, logs / f'{exe}.log') for exe, args in nodes}
    run = Run()
    rclpy.init()
    probe = rclpy.create_node('avar_pipeline_probe', namespace=f'/{namespace.strip("/")}')
    deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT)

    def seen(table):
        return lambda m: table.setdefault(stamp_to_ns(m.header.stamp), time.time())

    def activity(msg):
        run.activities.append((time.time(), msg))
        if on_activity:
            on_activity(run, msg)

    def truth(msg):
        run.truth_stamps.append(stamp_to_ns(msg.header.stamp))
        run.truth_labels.append(msg.label)

    def diagnostics(msg):
        for status in msg.status:
            run.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}
            run.levels[status.name] = status.level

    def audio(msg):
        run.audio += 1
        run.audio_answers[stamp_to_ns(msg.header.stamp)] = (
            stamp_to_ns(msg.window_start), msg.label, float(msg.confidence))

    probe.create_subscription(SkeletonArray, topics.OPENPOSE_SKELETONS, seen(run.raw), deep)
    probe.create_subscription(SkeletonStamped, topics.REFINED_SKELETON, seen(run.refined), deep)
    probe.create_subscription(ActivityProbabilities, topics.VISION_PROBABILITIES,
                              seen(run.vision), deep)
    probe.create_subscription(ActivityProbabilities, topics.AUDIO_PROBABILITIES, audio,
                              qos.RESULTS)

    def transcript(msg):
        seen(run.transcripts)(msg)
        run.heard.append(msg.text)

    probe.create_subscription(Transcript, topics.SPEECH_TRANSCRIPT, transcript, qos.RESULTS)
    probe.create_subscription(MarkerArray, topics.MARKERS,
                              lambda m: run.markers.setdefault(
                                  stamp_to_ns(m.markers[0].header.stamp), time.time()), deep)
    probe.create_subscription(Activity, topics.ACTIVITY, activity, qos.RESULTS)
    probe.create_subscription(GroundTruth, topics.GROUND_TRUTH, truth,
                              QoSProfile(depth=10000))
    probe.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, diagnostics, 50)
    try:
        _wait_until_ready(probe, processes, logs, audio=speech == 'audio')
        sim_exe, sim_yaml = SIMULATOR
        sim = start_node(sim_exe, [
            '--params-file', str(config / sim_yaml),
            '-p', f'recording:={recording or share_path("data", "demo_session.npz")}',
            '-p', f'rate:={float(rate)}',
            # the replay waits until the pipeline node and the probe match each input, then
            # leaves the subscribers time to match it back before the first frame
            '-p', 'wait_for_subscribers:=2', '-p', 'start_delay:=1.0', *node_ros_args(namespace),
            *(['-p', 'publish_clock:=true'] if sim_time else []), *sim_args,
            *(['-p', 'audio:=espeak'] if speech == 'audio' else [])],
            logs / f'{sim_exe}.log')
        processes[sim_exe] = sim
        while sim.poll() is None and not (stop_when and stop_when(run)):
            rclpy.spin_once(probe, timeout_sec=0.05)
            _check_alive(processes, logs, allow_exit=sim_exe)
        stop_node(sim)
        tail = time.monotonic() + 2.5
        while time.monotonic() < tail:
            rclpy.spin_once(probe, timeout_sec=0.05)
        if sim.returncode != 0:
            raise RuntimeError(f'sensor_sim_node exited with {sim.returncode}; see {logs}')
    finally:
        probe.destroy_node()
        rclpy.try_shutdown()
        for process in processes.values():
            stop_node(process)
    return run


def _wait_until_ready(probe, processes, logs, timeout=90.0, audio=False) -> None:
    """Spin until every pipeline topic has its publisher and subscriber (models loaded)."""
    import rclpy

    from avar_ros.ros import topics
    needed = (topics.REFINED_SKELETON, topics.VISION_PROBABILITIES, topics.AUDIO_PROBABILITIES,
              topics.ACTIVITY, topics.MARKERS)
    listened = (topics.OPENPOSE_SKELETONS, topics.SPEECH_TRANSCRIPT, topics.REFINED_SKELETON,
                topics.VISION_PROBABILITIES, topics.AUDIO_PROBABILITIES, topics.ACTIVITY)
    deadline = time.monotonic() + timeout
    # the probe subscribes to every listened topic too: a node's subscription makes it 2
    while not (all(probe.count_publishers(t) for t in needed)
               and all(probe.count_subscribers(t) >= 2 for t in listened)
               and (not audio or probe.count_subscribers(topics.AUDIO) >= 1)):
        rclpy.spin_once(probe, timeout_sec=0.1)
        _check_alive(processes, logs)
        if time.monotonic() > deadline:
            raise RuntimeError(f'the pipeline did not come up within {timeout:.0f} s; see {logs}')
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        rclpy.spin_once(probe, timeout_sec=0.05)


def _check_alive(processes, logs, allow_exit='') -> None:
    for name, process in processes.items():
        if name != allow_exit and process.poll() is not None:
            log = (logs / f'{name}.log').read_text(errors='replace')[-3000:]
            raise RuntimeError(f'{name} exited with {process.returncode}:\n{log}')


def scored(run: Run):
    """Per activity: (stamp, Activity, ground truth of its window, latency from its last frame)."""
    from avar_ros.core.scoring import window_truth
    from avar_ros.ros.conversions import stamp_to_ns

    stamps = np.asarray(run.truth_stamps, np.int64)
    order = np.argsort(stamps)
    stamps, labels = stamps[order], [run.truth_labels[i] for i in order]
    rows = []
    for received, msg in run.activities:
        end, start = stamp_to_ns(msg.header.stamp), stamp_to_ns(msg.vision.window_start)
        rows.append((end, msg, window_truth(stamps, labels, start, end),
                     received - run.raw.get(end, end * 1e-9)))
    return rows


def run_demo(args) -> int:
    """Replay the demo session, print every /avar/activity, then the summary."""
    from avar_ros.core.scoring import accuracy, latency_summary
    import os
    dds = 'network' if os.environ.get('AVAR_DDS') == 'network' else 'loopback'
    print('avar demo: replaying the bundled SYNTHETIC session (generated people, not real '
          'recordings) through pose_refiner, vision_classifier, audio_classifier and fusion '
          '(markers draws /avar/markers for RViz), '
          f"{'in one process' if args.all_in_one else 'each its own process'} over Fast DDS "
          f'({dds})')
    print(f"{'time':>8}  {'activity':<9} {'conf':>5}  {'speech':<7} {'vision':<9} "
          f"{'truth':<9}")
    first = []

    def show(run, msg):
        from avar_ros.core.scoring import window_truth
        from avar_ros.ros.conversions import stamp_to_ns
        end, start = stamp_to_ns(msg.header.stamp), stamp_to_ns(msg.vision.window_start)
        first.append(run.truth_stamps[0] if run.truth_stamps else start)
        truth = window_truth(np.asarray(run.truth_stamps, np.int64), run.truth_labels, start, end)
        mark = '' if not truth else ('ok' if msg.label == truth else 'x')
        print(f'{(end - first[0]) * 1e-9:7.1f}s  {msg.label:<9} {msg.confidence:5.2f}  '
              f"{'yes' if msg.used_audio else 'no':<7} {msg.vision.label:<9} "
              f"{truth or '-':<9} {mark}", flush=True)

    run = run_pipeline(args.recording, args.rate, show, args.all_in_one, args.namespace,
                       args.sim_time, speech=args.speech)
    rows = scored(run)
    truth = [t for _, _, t, _ in rows]
    latency = latency_summary([lat for *_, lat in rows])
    inside = sum(t != '' for t in truth)
    print(f'\nsummary over {len(rows)} windows ({inside} inside an activity), '
          f'{run.audio} utterances classified, '
          f'{sum(m.used_audio for _, m, _, _ in rows)} windows fused with speech:')
    vision = accuracy([m.vision.label for _, m, _, _ in rows], truth)
    print(f'  accuracy vision alone: {vision:.1%}')
    print(f'  accuracy fused:        {accuracy([m.label for _, m, _, _ in rows], truth):.1%}')
    print(f"  unknown: {sum(m.label == 'unknown' for _, m, _, _ in rows)} fused answers, "
          f"{sum(m.vision.label == 'unknown' for _, m, _, _ in rows)} vision answers "
          "(counted as wrong above)")
    print(f"  latency last frame of a window -> /avar/activity: median {latency['median_ms']:.1f} "
          f"ms, p99 {latency['p99_ms']:.1f} ms")
    if args.speech == 'audio':
        print(f'  speech_node heard {len(run.heard)} utterances in the espeak-ng audio '
              '(synthetic voice):')
        for text in run.heard:
            print(f'    {text!r}')
    print('  (synthetic data: these figures are not results on real people)')
    recording = args.recording or share_path('data', 'demo_session.npz')
    if args.activities or args.figure:
        from avar_ros.cli.plot import activity_log, session_figure, write_log
        entries = activity_log(run, recording, args.rate)
    if args.activities:
        write_log(args.activities, entries)
        print(f'activity log: {args.activities}')
    if args.figure:
        from avar_ros.core.data.readers import load_recording
        from avar_ros.nodes.sensor_sim_node import find_recording
        session_figure(load_recording(find_recording(str(recording))), entries, args.figure,
                       f'avar demo, SYNTHETIC session {Path(recording).name}: fused '
                       f'{accuracy([m.label for _, m, _, _ in rows], truth):.1%}, '
                       f'vision alone {vision:.1%}')
        print(f'session picture: {args.figure}')
    return 0 if rows else 1


def bench_pipeline(args) -> int:
    """End-to-end latency split into hops at each replay rate, and whether anything was lost."""
    from avar_ros.core.scoring import latency_summary
    from avar_ros.ros.conversions import stamp_to_ns
    print('| replay rate | frames | refined | windows | activities | lost | '
          'refiner hop | vision hop | fusion hop | end to end (median / p99) | '
          'processing in the nodes | DDS transport + scheduling |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for rate in [float(r) for r in args.rates.split(',')]:
        run = run_pipeline(args.recording, rate, all_in_one=args.all_in_one)
        hops = {name: latency_summary([run_b[s] - run_a[s] for s in run_b if s in run_a])
                for name, run_a, run_b in (
                    ('refiner', run.raw, run.refined), ('vision', run.refined, run.vision),
                    ('fusion', run.vision, {stamp_to_ns(m.header.stamp): t
                                            for t, m in run.activities}))}
        e2e = latency_summary([lat for *_, lat in scored(run)])
        frames = len(run.truth_stamps)
        refiner = run.diagnostics.get('pose_refiner', {})
        vision = run.diagnostics.get('vision_classifier', {})
        processing = sum(float(run.diagnostics.get(node, {}).get('processing_ms_median', 'nan'))
                         for node in ('pose_refiner', 'vision_classifier', 'fusion'))
        # lost = messages a node never received (the refiner legitimately refines fewer frames
        # than it receives: empty frames, ghost-only frames)
        lost = (frames - int(refiner.get('frames_in', 0))
                + int(refiner.get('frames_out', 0)) - int(vision.get('frames_in', 0))
                + len(run.vision) - len(run.activities))
        print(f'| {rate:g}x | {frames} | {refiner.get("frames_out", "?")} | {len(run.vision)} | '
              f'{len(run.activities)} | {lost} | '
              + ' | '.join(f"{hops[h]['median_ms']:.1f} ms"
                           for h in ('refiner', 'vision', 'fusion'))
              + f" | {e2e['median_ms']:.1f} / {e2e['p99_ms']:.1f} ms | {processing:.1f} ms | "
              f"{e2e['median_ms'] - processing:.1f} ms |", flush=True)
    return 0
