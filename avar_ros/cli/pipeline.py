"""`avar demo` (the main job) and `avar bench pipeline`: the whole pipeline over Fast DDS."""
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List

import numpy as np

from avar_ros.core.share import share_path
from avar_ros.nodes import PIPELINE, SIMULATOR


def register(commands, bench) -> None:
    """Add `avar demo` and `avar bench pipeline`."""
    demo = commands.add_parser(
        'demo', help='main job: replay the bundled synthetic session through the whole pipeline')
    demo.add_argument('--recording', default='',
                      help='recording to replay (default: the bundled synthetic demo session)')
    demo.add_argument('--rate', type=float, default=1.0, help='replay speed factor')
    demo.add_argument('--all-in-one', action='store_true',
                      help='run the four nodes in one process (avar_all_node)')
    demo.set_defaults(handler=run_demo)
    parser = bench.add_parser('pipeline', help='end-to-end latency per hop and the fastest '
                                               'lossless replay rate')
    parser.add_argument('--recording', default='', help='default: the bundled demo session')
    parser.add_argument('--rates', default='1,2,4,8', help='replay rates to try, increasing')
    parser.set_defaults(handler=bench_pipeline)


@dataclass
class Run:
    """What a probe saw on every topic of one pipeline run (times are receive times, seconds)."""

    raw: Dict[float, float] = field(default_factory=dict)
    refined: Dict[float, float] = field(default_factory=dict)
    vision: Dict[float, float] = field(default_factory=dict)
    activities: List[tuple] = field(default_factory=list)  # (receive time, Activity)
    audio: int = 0
    truth_stamps: List[float] = field(default_factory=list)
    truth_labels: List[str] = field(default_factory=list)
    diagnostics: Dict[str, Dict[str, str]] = field(default_factory=dict)


def run_pipeline(recording: str, rate: float, on_activity=None, all_in_one=False) -> Run:
    """Start the nodes and sensor_sim as processes, replay `recording`, return what was seen."""
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from avar_msgs.msg import Activity, ActivityProbabilities, GroundTruth, SkeletonArray
    from avar_msgs.msg import SkeletonStamped
    from avar_ros.cli.processes import start_node, stop_node
    from avar_ros.ros import qos, topics
    from avar_ros.ros.conversions import stamp_to_sec
    from diagnostic_msgs.msg import DiagnosticArray

    config = share_path('config')
    logs = Path(tempfile.mkdtemp(prefix='avar_run_'))
    nodes = [('avar_all_node', [a for _, yaml in PIPELINE
                                for a in ('--params-file', str(config / yaml))])] if all_in_one \
        else [(exe, ['--params-file', str(config / yaml)]) for exe, yaml in PIPELINE]
    processes = {exe: start_node(exe, args, logs / f'{exe}.log') for exe, args in nodes}
    run = Run()
    rclpy.init()
    probe = rclpy.create_node('avar_pipeline_probe')
    deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT)

    def seen(table):
        return lambda m: table.setdefault(stamp_to_sec(m.header.stamp), time.time())

    def activity(msg):
        run.activities.append((time.time(), msg))
        if on_activity:
            on_activity(run, msg)

    def truth(msg):
        run.truth_stamps.append(stamp_to_sec(msg.header.stamp))
        run.truth_labels.append(msg.label)

    def diagnostics(msg):
        for status in msg.status:
            run.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    def audio(_):
        run.audio += 1

    probe.create_subscription(SkeletonArray, topics.OPENPOSE_SKELETONS, seen(run.raw), deep)
    probe.create_subscription(SkeletonStamped, topics.REFINED_SKELETON, seen(run.refined), deep)
    probe.create_subscription(ActivityProbabilities, topics.VISION_PROBABILITIES,
                              seen(run.vision), deep)
    probe.create_subscription(ActivityProbabilities, topics.AUDIO_PROBABILITIES, audio,
                              qos.RESULTS)
    probe.create_subscription(Activity, topics.ACTIVITY, activity, qos.RESULTS)
    probe.create_subscription(GroundTruth, topics.GROUND_TRUTH, truth,
                              QoSProfile(depth=10000))
    probe.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, diagnostics, 50)
    try:
        _wait_until_ready(probe, processes, logs)
        sim_exe, sim_yaml = SIMULATOR
        sim = start_node(sim_exe, [
            '--params-file', str(config / sim_yaml),
            '-p', f'recording:={recording or share_path("data", "demo_session.npz")}',
            '-p', f'rate:={float(rate)}',
            # time for the new participant to be discovered before its first frame
            '-p', 'start_delay:=2.0'], logs / f'{sim_exe}.log')
        processes[sim_exe] = sim
        while sim.poll() is None:
            rclpy.spin_once(probe, timeout_sec=0.05)
            _check_alive(processes, logs, allow_exit=sim_exe)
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


def _wait_until_ready(probe, processes, logs, timeout=90.0) -> None:
    """Spin until every pipeline topic has its publisher and subscriber (models loaded)."""
    import rclpy

    from avar_ros.ros import topics
    needed = (topics.REFINED_SKELETON, topics.VISION_PROBABILITIES, topics.AUDIO_PROBABILITIES,
              topics.ACTIVITY)
    listened = (topics.OPENPOSE_SKELETONS, topics.SPEECH_TRANSCRIPT, topics.REFINED_SKELETON,
                topics.VISION_PROBABILITIES, topics.AUDIO_PROBABILITIES)
    deadline = time.monotonic() + timeout
    while not (all(probe.count_publishers(t) for t in needed)
               and all(probe.count_subscribers(t) >= 2 if t in needed else
                       probe.count_subscribers(t) >= 1 for t in listened)):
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
    from avar_ros.ros.conversions import stamp_to_sec

    stamps = np.asarray(run.truth_stamps)
    order = np.argsort(stamps)
    stamps, labels = stamps[order], [run.truth_labels[i] for i in order]
    rows = []
    for received, msg in run.activities:
        end, start = stamp_to_sec(msg.header.stamp), stamp_to_sec(msg.vision.window_start)
        rows.append((end, msg, window_truth(stamps, labels, start, end),
                     received - run.raw.get(end, end)))
    return rows


def run_demo(args) -> int:
    """Replay the demo session, print every /avar/activity, then the summary."""
    from avar_ros.core.scoring import accuracy, latency_summary
    print('avar demo: replaying the bundled SYNTHETIC session (generated people, not real '
          'recordings) through pose_refiner, vision_classifier, audio_classifier and fusion, '
          'each its own process over Fast DDS (loopback)')
    print(f"{'time':>8}  {'activity':<9} {'conf':>5}  {'speech':<7} {'vision':<9} "
          f"{'truth':<9}")
    first = []

    def show(run, msg):
        from avar_ros.core.scoring import window_truth
        from avar_ros.ros.conversions import stamp_to_sec
        end, start = stamp_to_sec(msg.header.stamp), stamp_to_sec(msg.vision.window_start)
        first.append(run.truth_stamps[0] if run.truth_stamps else start)
        truth = window_truth(np.asarray(run.truth_stamps), run.truth_labels, start, end)
        mark = '' if not truth else ('ok' if msg.label == truth else 'x')
        print(f'{end - first[0]:7.1f}s  {msg.label:<9} {msg.confidence:5.2f}  '
              f"{'yes' if msg.used_audio else 'no':<7} {msg.vision.label:<9} "
              f"{truth or '-':<9} {mark}", flush=True)

    run = run_pipeline(args.recording, args.rate, show, args.all_in_one)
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
    print('  (synthetic data: these figures are not results on real people)')
    return 0 if rows else 1


def bench_pipeline(args) -> int:
    """End-to-end latency split into hops at each replay rate, and whether anything was lost."""
    from avar_ros.core.scoring import latency_summary
    from avar_ros.ros.conversions import stamp_to_sec
    print('| replay rate | frames | refined | windows | activities | lost | '
          'refiner hop | vision hop | fusion hop | end to end (median / p99) | '
          'processing in the nodes | DDS transport + scheduling |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for rate in [float(r) for r in args.rates.split(',')]:
        run = run_pipeline(args.recording, rate)
        hops = {name: latency_summary([run_b[s] - run_a[s] for s in run_b if s in run_a])
                for name, run_a, run_b in (
                    ('refiner', run.raw, run.refined), ('vision', run.refined, run.vision),
                    ('fusion', run.vision, {stamp_to_sec(m.header.stamp): t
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
