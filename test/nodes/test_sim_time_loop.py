"""The pipeline on sim time, replaying one recording twice with its own stamps.

sensor_sim publishes /clock and loops: every pass carries the same stamps and /clock jumps back
at the loop, as `ros2 bag play --clock --loop` does. Both passes must be answered alike.
"""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import Activity, ActivityProbabilities, GroundTruth, SkeletonStamped
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.stamps import NS_PER_S
from avar_ros.nodes import PIPELINE, SIMULATOR
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import stamp_to_ns

pytestmark = pytest.mark.ros
DEEP = QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT)
RELIABLE = QoSProfile(depth=10000)


def passes(stamps):
    """Split a list of int ns stamps where they jump back: one list per replay pass."""
    out = [[]]
    for t in stamps:
        if out[-1] and t < out[-1][-1] - NS_PER_S:
            out.append([])
        out[-1].append(t)
    return out


def test_looped_replay_on_sim_time_is_answered_in_both_passes(domain_id, tmp_path):
    session = generate_session(31, duration=8.0)
    session.save(tmp_path / 'session.npz')
    nodes = [NodeProcess(exe, domain_id, ['--params-file', str(CONFIG / yaml),
                                          '-p', 'use_sim_time:=true']) for exe, yaml in PIPELINE]
    try:
        with RosProbe(domain_id) as probe:
            stamps = {name: [] for name in ('refined', 'vision', 'activity', 'truth')}
            for name, msg_type, topic, profile in (
                    ('refined', SkeletonStamped, topics.REFINED_SKELETON, DEEP),
                    ('vision', ActivityProbabilities, topics.VISION_PROBABILITIES, RELIABLE),
                    ('activity', Activity, topics.ACTIVITY, qos.RESULTS),
                    ('truth', GroundTruth, topics.GROUND_TRUTH, RELIABLE)):
                probe.node.create_subscription(
                    msg_type, topic,
                    lambda m, name=name: stamps[name].append(stamp_to_ns(m.header.stamp)),
                    profile)
            clock = probe.collect(Clock, topics.CLOCK, 10)
            diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 100)
            assert probe.spin_until(lambda: probe.node.count_publishers(topics.ACTIVITY) and
                                    probe.node.count_subscribers(topics.OPENPOSE_SKELETONS),
                                    90.0), [n.output() for n in nodes]
            exe, yaml = SIMULATOR
            sim = NodeProcess(exe, domain_id, [
                '--params-file', str(CONFIG / yaml), '-p', f'recording:={tmp_path}/session.npz',
                '-p', 'publish_clock:=true', '-p', 'loop:=true', '-p', 'wait_for_subscribers:=1',
                # sensor_sim waits for the skeleton and transcript readers only: give the probe's
                # ground-truth reader time to match too (a loaded CI run lost its first 20 frames)
                '-p', 'start_delay:=3.0'])
            nodes.append(sim)
            assert probe.spin_until(lambda: len(stamps['truth']) >= 2 * len(session), 60.0), \
                (len(stamps['truth']), sim.output())
            sim.stop()
            probe.spin_for(1.0)
            truth = passes(stamps['truth'])
            assert [len(p) for p in truth] == [len(session)] * 2
            assert truth[1] == truth[0]  # own stamps, twice
            for name in ('refined', 'vision', 'activity'):
                first, second = passes(stamps[name])[:2]
                print(f'{name}: {len(first)} in the first pass, {len(second)} in the second')
                assert len(first) >= (0.8 * len(session) if name == 'refined' else 3), name
                assert abs(len(second) - len(first)) <= 0.1 * len(first), name
            ticks = [stamp_to_ns(c.clock) for c in clock]
            assert len(passes(ticks)) == 2  # /clock jumped back once, at the loop
            assert abs(min(ticks) - truth[0][0]) <= NS_PER_S // 10
            # the nodes' own clocks followed /clock: their diagnostics are stamped in sim time
            node_stamps = [stamp_to_ns(a.header.stamp) for a in diagnostics
                           if a.status[0].name == 'pose_refiner']
            margin = NS_PER_S // 10
            assert node_stamps and all(min(ticks) - margin <= t <= max(ticks) + margin
                                       for t in node_stamps if t > 0)
            counters = {}
            for array in diagnostics:
                status = array.status[0]
                counters[status.name] = {kv.key: kv.value for kv in status.values}
            for name in ('pose_refiner', 'vision_classifier'):
                assert counters[name].get('time_jumped_back') == '1', (name, counters[name])
            assert int(counters['fusion'].get('time_jumped_back', 0)) >= 1
            assert all(n.alive() for n in nodes[:-1])
    finally:
        for node in nodes:
            node.stop()
    assert np.all([n.process.returncode == 0 for n in nodes]), [n.output() for n in nodes]
