"""Bounded memory: audio_node and vision_node under a long stream of ever new input, and fusion.

CI size by default (seconds); the issue's size with `AVAR_SOAK=full` (an hour or more on a
loaded 2-core machine), or any size with AVAR_SOAK_SKELETONS / AVAR_SOAK_WORDS:
    AVAR_SOAK=full python -m pytest -q -s test/nodes/test_soak.py
Resident memory (VmRSS) of the node process is read after a warm-up (a tenth of the feed) and at
the end; growth must stay below 5 MB. The CI size cannot expose a slow leak; the full size can.
"""
import os
import random
import string

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import ActivityProbabilities, SkeletonStamped, Transcript
from avar_ros.cli.processes import resident_mb
from avar_ros.nodes.fusion_node import MAX_REPORTED_MISMATCHES
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton

pytestmark = pytest.mark.ros
FULL = os.environ.get('AVAR_SOAK') == 'full'
SKELETONS = int(os.environ.get('AVAR_SOAK_SKELETONS', 1_000_000 if FULL else 30_000))
WORDS = int(os.environ.get('AVAR_SOAK_WORDS', 100_000 if FULL else 1_000))
GROWTH_MB = 5.0
EPOCH = 1_765_800_000


def counter(diagnostics, node, key) -> int:
    """The newest value of counter `key` that `node` published on /diagnostics."""
    found = [kv.value for a in diagnostics for s in a.status if s.name == node
             for kv in s.values if kv.key == key]
    return int(found[-1]) if found else 0


def test_vision_node_memory_stays_flat_under_a_million_tiny_stamp_steps(domain_id):
    args = ['--params-file', str(CONFIG / 'vision_classifier.yaml')]
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        pub = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        assert probe.wait_for_subscribers(pub), node.output()
        joints = np.random.default_rng(0).uniform(0.1, 1.0, (25, 4)).astype(np.float32)
        msg = SkeletonStamped(is_3d=True, skeleton=array_to_skeleton(joints))
        msg.header.stamp.sec = EPOCH
        warm = None
        for i in range(SKELETONS):  # 1 us steps: a million frames span 1 s of stamps
            msg.header.stamp.nanosec = i * 1000 % 1_000_000_000
            msg.header.stamp.sec = EPOCH + i * 1000 // 1_000_000_000
            pub.publish(msg)
            if i % 8 == 7:  # paced below what the node takes (its queue keeps 10)
                probe.executor.spin_once(timeout_sec=0.002)
            if i % 5000 == 4999:  # and never far ahead of it
                probe.spin_until(lambda: counter(diagnostics, 'vision_classifier', 'frames_in')
                                 >= 0.8 * i - 5000, 3.0)
            if warm is None and i >= SKELETONS // 10:
                warm = resident_mb(node.process.pid)
        received = counter(diagnostics, 'vision_classifier', 'frames_in')
        probe.spin_until(lambda: counter(diagnostics, 'vision_classifier', 'frames_in')
                         > received, 3.0)
        probe.spin_for(2.0)  # let it finish what it holds
        received = counter(diagnostics, 'vision_classifier', 'frames_in')
        growth = resident_mb(node.process.pid) - warm
        print(f'vision_node: {received} of {SKELETONS} skeletons received, resident '
              f'{warm:.1f} MB after warm-up, growth {growth:+.2f} MB')
        assert received >= 0.5 * SKELETONS
        assert counter(diagnostics, 'vision_classifier', 'buffered_frames') <= 1000
        assert growth < GROWTH_MB
        assert node.alive()


def test_audio_node_memory_stays_flat_under_a_hundred_thousand_new_words(domain_id):
    args = ['--params-file', str(CONFIG / 'audio_classifier.yaml')]
    rng = random.Random(0)
    words = set()
    while len(words) < WORDS:
        words.add(''.join(rng.choice(string.ascii_lowercase) for _ in range(9)))
    with NodeProcess('audio_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        pub = probe.node.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
        assert probe.wait_for_subscribers(pub, timeout=40.0), node.output()
        warm = None
        for i, word in enumerate(sorted(words)):
            msg = Transcript(text=f'let me {word} the bowl', confidence=1.0)
            msg.header.stamp.sec = msg.start.sec = EPOCH + i
            pub.publish(msg)
            # every such line gives a result: at most 20 in flight (the queue keeps 50)
            probe.spin_until(lambda: len(out) >= i - 20, 5.0)
            if warm is None and i >= WORDS // 10:
                warm = resident_mb(node.process.pid)
        assert probe.spin_until(lambda: len(out) == WORDS, 30.0), (len(out), node.output())
        growth = resident_mb(node.process.pid) - warm
        print(f'audio_node: {WORDS} distinct new words, resident {warm:.1f} MB after warm-up, '
              f'growth {growth:+.2f} MB')
        assert growth < GROWTH_MB
        assert node.alive()


def test_fusion_logs_at_most_16_distinct_wrong_class_lists_and_counts_them_all(domain_id):
    args = ['--params-file', str(CONFIG / 'fusion.yaml')]
    with NodeProcess('fusion_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        pub = probe.node.create_publisher(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                          qos.RESULTS)
        assert probe.wait_for_subscribers(pub), node.output()
        for i in range(40):  # every message a class list of its own
            msg = ActivityProbabilities(source='vision', labels=[f'class_{i}', 'other'],
                                        probabilities=[0.5, 0.5], label=f'class_{i}')
            msg.header.stamp.sec = EPOCH + i
            pub.publish(msg)
        assert probe.spin_until(lambda: counter(diagnostics, 'fusion',
                                                'vision_class_mismatch') == 40, 10.0)
        assert node.output().count('differ from the fusion model') == MAX_REPORTED_MISMATCHES
        assert node.alive()
