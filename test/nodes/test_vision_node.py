"""vision_node as an installed process over Fast DDS, judged by what crosses the wire."""
import sys
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import ActivityProbabilities, Keypoint, SkeletonStamped
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.model_file import save_model
from avar_ros.core.vision.window import SlidingWindows
from avar_ros.ros import qos, topics
from avar_ros.core.stamps import NS_PER_S
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp, stamp_to_ns

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'core' / 'vision'))
from vision_helpers import random_model  # noqa: E402

pytestmark = pytest.mark.ros
PACE = 0.01  # seconds between published skeletons (stamps, not this pace, drive the windows)
PARAMS = ['--params-file', str(CONFIG / 'vision_classifier.yaml')]
START = 1_780_000_000 * NS_PER_S + 123_456_789  # ns: an epoch-scale first stamp, odd nanoseconds


@pytest.fixture(scope='module')
def model_path(tmp_path_factory):
    """A conf1 model file of random weights (the protocol does not depend on training)."""
    path = tmp_path_factory.mktemp('vision') / 'vision_random.npz'
    save_model(path, random_model('conf1', seed=5))
    return path


@pytest.fixture(scope='module')
def stream():
    """A refined SYNTHETIC clip of 5 s at 30 fps, restamped from START (int ns)."""
    stamps, joints = PoseRefiner().refine_sequence(generate_clip('wipe', seed=3, duration=5.0))
    return stamps - stamps[0] + START, joints


def message(stamp, joints, is_3d=True):
    """A SkeletonStamped at `stamp` (int ns)."""
    msg = SkeletonStamped(is_3d=is_3d, skeleton=array_to_skeleton(joints))
    msg.header.stamp = ns_to_stamp(stamp)
    msg.header.frame_id = 'head_camera'
    return msg


def start(probe, node):
    """Subscribe to the outputs; return (results, diagnostics, skeleton publisher)."""
    results = probe.collect(ActivityProbabilities, topics.VISION_PROBABILITIES, qos.RESULTS)
    diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
    publisher = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
    assert probe.wait_for_subscribers(publisher) and probe.wait_for_publishers(
        topics.VISION_PROBABILITIES), node.output()
    probe.spin_for(0.3)
    return results, diagnostics, publisher


def test_windows_every_hop_stamped_with_their_last_frame_and_equal_to_the_core(
        domain_id, model_path, stream):
    stamps, joints = stream
    args = PARAMS + ['-p', f'model_path:={model_path}', '-p', 'hop:=1.0']
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        results, _, publisher = start(probe, node)
        expected = SlidingWindows(2.0, 1.0).windows(stamps, joints)
        assert len(expected) == 3
        probe.publish_paced(publisher, [message(t, j) for t, j in zip(stamps, joints)], PACE)
        assert probe.spin_until(lambda: len(results) == 3, 5.0), (len(results), node.output())
        classifier = VisionClassifier.load(model_path)
        ends = [stamp_to_ns(r.header.stamp) for r in results]
        np.testing.assert_allclose(np.diff(ends) / NS_PER_S, 1.0, atol=0.05)
        assert abs(ends[0] - (START + 2 * NS_PER_S)) < 0.05 * NS_PER_S
        frames = {(s.sec, s.nanosec) for s in map(ns_to_stamp, stamps)}
        matched = 0
        for r in results:
            assert r.source == 'vision' and list(r.labels) == classifier.classes
            assert sum(r.probabilities) == pytest.approx(1.0, abs=1e-5)
            assert r.label == r.labels[int(np.argmax(r.probabilities))]
            # both stamps are a frame's stamp, field for field
            assert (r.header.stamp.sec, r.header.stamp.nanosec) in frames
            assert (r.window_start.sec, r.window_start.nanosec) in frames
            assert stamp_to_ns(r.window_start) >= stamp_to_ns(r.header.stamp) - 2_002_000_000
            window = [w for w in expected if w.end == stamp_to_ns(r.header.stamp)]
            if window and window[0].start == stamp_to_ns(r.window_start):
                p = classifier.probabilities([(window[0].seconds, window[0].joints)])[0]
                matched += np.allclose(r.probabilities, p, atol=1e-5)
        assert matched >= 2, node.output()  # the node computes what the core computes


def test_bad_skeletons_are_counted_and_survived(domain_id, model_path, stream):
    stamps, joints = stream
    args = PARAMS + ['-p', f'model_path:={model_path}']
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        results, diagnostics, publisher = start(probe, node)
        short = message(START, joints[0])
        short.skeleton.keypoints = short.skeleton.keypoints[:18]
        nan = message(START, joints[0])
        nan.skeleton.keypoints[3] = Keypoint(x=float('nan'), y=0.0, z=1.0, confidence=0.9)
        flat = message(START, joints[0], is_3d=False)
        half = len(stamps) // 2
        good = [message(t, j) for t, j in zip(stamps, joints)]
        probe.publish_paced(
            publisher, [short, nan, flat] + good[:half] + [good[half - 5]] + good[half:], PACE)
        assert probe.spin_until(lambda: len(results) >= 2, 5.0), node.output()
        assert node.alive()

        def counters():
            for array in diagnostics:
                for status in array.status:
                    if status.name == 'vision_classifier':
                        yield {kv.key: kv.value for kv in status.values}
        assert probe.spin_until(lambda: any(
            c.get('bad_stamp_not_increasing') for c in counters()), 3.0)
        last = list(counters())[-1]
        for key in ('bad_wrong_joint_count', 'bad_non_finite', 'bad_wrong_dimension',
                    'bad_stamp_not_increasing'):
            assert last.get(key) == '1', (key, last)
        assert float(last['processing_ms_median']) > 0


def test_too_sparse_windows_are_skipped_not_guessed(domain_id, model_path, stream):
    stamps, joints = stream
    args = PARAMS + ['-p', f'model_path:={model_path}', '-p', 'min_frames:=40']
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        results, diagnostics, publisher = start(probe, node)
        probe.publish_paced(
            publisher, [message(t, j) for t, j in zip(stamps[::2], joints[::2])], PACE)
        probe.spin_for(1.5)
        assert results == []
        values = [kv for a in diagnostics for s in a.status for kv in s.values]
        assert any(kv.key == 'skipped_too_few_frames' and int(kv.value) >= 2 for kv in values)


def test_missing_model_file_stops_the_node_with_a_clear_message(domain_id, tmp_path):
    args = PARAMS + ['-p', f'model_path:={tmp_path / "absent.npz"}']
    node = NodeProcess('vision_node', domain_id, args)
    node.process.wait(30)
    assert node.process.returncode == 1
    assert 'cannot start' in node.output() and 'absent.npz' in node.output()


def test_default_model_is_the_installed_one(domain_id, stream):
    stamps, joints = stream
    with NodeProcess('vision_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        results, _, publisher = start(probe, node)
        probe.publish_paced(publisher, [message(t, j) for t, j in zip(stamps, joints)], PACE)
        assert probe.spin_until(lambda: len(results) >= 1, 5.0), node.output()
        assert 'share/avar_ros/models/vision_default.npz' in node.output()
