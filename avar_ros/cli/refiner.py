"""`avar bench refiner`: throughput and CPU time per frame of the pose refiner."""
import time

import numpy as np


def register(commands, bench) -> None:
    """Add `avar bench refiner`."""
    parser = bench.add_parser('refiner', help='pose_refiner throughput (core and node over DDS)')
    parser.add_argument('--skeletons', type=int, default=5, help='detections per frame')
    parser.add_argument('--rates', default='30,100,300,1000,0',
                        help='send rates in Hz for the node test (0 = as fast as possible)')
    parser.add_argument('--seconds', type=float, default=4.0, help='duration of each rate')
    parser.set_defaults(handler=bench_refiner)


def synthetic_frames(count: int, skeletons: int, seed: int = 0) -> np.ndarray:
    """Random synthetic frames (count, skeletons, 25, 4): a person plus ghosts, legs undetected."""
    rng = np.random.default_rng(seed)
    frames = rng.normal(0, 0.3, (count, skeletons, 25, 4)).astype(np.float32)
    frames[..., 3] = rng.uniform(0.3, 0.9, frames.shape[:3])
    frames[:, 0, 19:, 3] = 0.0
    frames[:, 1:, 5, 3] = 0.02
    return frames


def selection_hits(selection: str, ghost_kind: str, seed: int = 3) -> tuple:
    """Frames (of a synthetic session) in which `selection` follows the real person.

    The session is generated without ghosts, so the person's index is known; each frame then gets
    two ghosts of `ghost_kind`: 'partial' (8 joints on an object, some very unsure: the
    generator's ghosts) or 'whole' (all 25 joints weakly detected, 0.05-0.3: a poster or chair
    silhouette), inserted at random positions.

    Returns:
        (frames with the real person followed, frames with output, frames).
    """
    from avar_ros.core.data.synthetic import generate_session
    from avar_ros.core.pose.refiner import PoseRefiner
    rng = np.random.default_rng(seed)
    session = generate_session(seed, duration=40.0, ghosts=0)
    refiner = PoseRefiner(selection=selection, smoothing_duration=0.0)
    hits = outputs = frames = 0
    for stamp, detections in zip(session.stamps, session.frames):
        if len(detections) != 1:
            continue
        real = detections[0]
        ghosts = rng.normal((0.8, 0.2, 2.6), 0.15, (2, 25, 3))
        conf = rng.uniform(0.05, 0.3, (2, 25))
        if ghost_kind == 'partial':
            conf[:, 8:] = 0.0
            conf[:, 0] = rng.uniform(0.01, 0.05, 2)
            conf = conf[:, rng.permutation(25)]
        ghosts = np.concatenate([ghosts, conf[..., None]], axis=2) * (conf[..., None] > 0)
        position = int(rng.integers(3))
        frame = np.insert(ghosts, position, real, axis=0).astype(np.float32)
        out = refiner.process(float(stamp), frame)
        frames += 1
        if out is not None:
            outputs += 1
            detected = real[:, 3] > 0
            hits += bool(np.allclose(out[detected], real[detected]))
    return hits, outputs, frames


def bench_refiner(args) -> int:
    """Measure the core per frame, then the installed node fed over Fast DDS at several rates."""
    from avar_ros.core.pose.refiner import PoseRefiner
    print('person selection on a SYNTHETIC session (40 s, legs behind the table undetected) with '
          'two ghosts per frame:')
    print('| ghosts | rule | real person followed | frames with output |')
    print('|---|---|---|---|')
    for kind in ('partial', 'whole'):
        for selection in ('thesis', 'robust'):
            hits, outputs, frames = selection_hits(selection, kind)
            print(f'| {kind} | {selection} | {hits / frames:.1%} | {outputs / frames:.1%} |')
    frames = synthetic_frames(3000, args.skeletons)
    refiner = PoseRefiner()
    start_cpu, start = time.process_time(), time.perf_counter()
    for i, frame in enumerate(frames):
        refiner.process(i / 30, frame)
    core_wall = (time.perf_counter() - start) / len(frames)
    core_cpu = (time.process_time() - start_cpu) / len(frames)
    print(f'core PoseRefiner.process, {args.skeletons} skeletons/frame: '
          f'{core_wall * 1e6:.0f} us/frame wall, {core_cpu * 1e6:.0f} us/frame CPU '
          f'({1 / core_cpu:.0f} frames/s per core)')
    print('pose_refiner_node over Fast DDS (installed executable, its own process):')
    print('| send rate (Hz) | sent | received | delivered | received/s | node CPU per frame |')
    print('|---|---|---|---|---|---|')
    for row in _bench_node(frames, [float(r) for r in args.rates.split(',')], args.seconds):
        rate = 'max' if row['rate'] == 0 else f"{row['rate']:.0f}"
        print(f"| {rate} | {row['sent']} | {row['received']} | "
              f"{row['received'] / row['sent']:.1%} | {row['fps']:.0f} | {row['cpu_us']:.0f} us |")
    return 0


def _bench_node(frames, rates, seconds):
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from avar_msgs.msg import SkeletonArray, SkeletonStamped
    from avar_ros.cli.processes import cpu_seconds, start_node, stop_node
    from avar_ros.ros import qos, topics
    from avar_ros.ros.conversions import array_to_skeleton, sec_to_stamp

    messages = [SkeletonArray(model='BODY_25', is_3d=True,
                              skeletons=[array_to_skeleton(s) for s in frame]) for frame in frames]
    process = start_node('pose_refiner_node')
    rclpy.init()
    node = rclpy.create_node('bench_refiner')
    received = []
    deep = QoSProfile(depth=len(messages), reliability=ReliabilityPolicy.BEST_EFFORT)
    node.create_subscription(SkeletonStamped, topics.REFINED_SKELETON,
                             lambda m: received.append(time.perf_counter()), deep)
    publisher = node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS, qos.SENSOR)
    rows, stamp = [], 1.0
    try:
        deadline = time.monotonic() + 30
        while (publisher.get_subscription_count() == 0
               or node.count_publishers(topics.REFINED_SKELETON) == 0):
            rclpy.spin_once(node, timeout_sec=0.1)
            if time.monotonic() > deadline:
                raise RuntimeError('pose_refiner_node did not come up within 30 s')
        rclpy.spin_once(node, timeout_sec=0.5)
        for rate in rates:
            count = len(messages) if rate == 0 else min(len(messages), int(rate * seconds))
            received.clear()
            cpu_before = cpu_seconds(process.pid)
            start = time.perf_counter()
            for i, msg in enumerate(messages[:count]):
                stamp += 1 / 30
                msg.header.stamp = sec_to_stamp(stamp)
                publisher.publish(msg)
                while rate > 0 and time.perf_counter() < start + (i + 1) / rate:
                    rclpy.spin_once(node, timeout_sec=0)
                rclpy.spin_once(node, timeout_sec=0)
            settle_until = time.monotonic() + 1.0
            while time.monotonic() < settle_until:
                rclpy.spin_once(node, timeout_sec=0.05)
            cpu = cpu_seconds(process.pid) - cpu_before
            span = (received[-1] - start) if received else float('nan')
            rows.append(dict(rate=rate, sent=count, received=len(received),
                             fps=len(received) / span, cpu_us=cpu / max(len(received), 1) * 1e6))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        stop_node(process)
    return rows
