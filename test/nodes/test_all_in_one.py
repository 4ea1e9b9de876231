"""avar_all_node as an installed process: bad input, the speech model missing, a raising model.

The five nodes share one process (one executor thread each); what fails in one must leave the
others answering, and /diagnostics must say what failed.
"""
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import QoSProfile, ReliabilityPolicy
from ros_harness import CONFIG, NodeProcess, RosProbe, installed_window_ends

from avar_msgs.msg import Activity, SkeletonArray, SkeletonStamped
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.core.vision.model_file import config_path, save_model
from avar_ros.nodes import PIPELINE
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp, stamp_to_ns

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'core' / 'vision'))
from vision_helpers import random_model  # noqa: E402

pytestmark = pytest.mark.ros
PARAMS = [a for _, yaml in PIPELINE for a in ('--params-file', str(CONFIG / yaml))]
PROBE_QUEUE = QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT)  # loses nothing
PACE = 1 / 30  # s between frames: the recorded rate (five nodes share one process and its GIL)
EPOCH = 1_765_800_000 * NS_PER_S + 123_456_789  # int ns, December 2026, odd nanoseconds


def frame(stamp, skeletons, ids=None, model='BODY_25'):
    """A SkeletonArray stamped `stamp` (int ns)."""
    ids = range(len(skeletons)) if ids is None else ids
    msg = SkeletonArray(model=model, is_3d=True, skeletons=[
        array_to_skeleton(s, i) for s, i in zip(skeletons, ids)])
    msg.header.stamp = ns_to_stamp(stamp)
    msg.header.frame_id = 'camera'
    return msg


def epoch_stamps(stamps, session):
    """Int ns stamps of the session's `stamps` (int ns, as the refiner's) moved to EPOCH."""
    return np.asarray(stamps, np.int64) - seconds_to_ns(session.stamps[0]) + EPOCH


def stream_with_bad_frames(session):
    """The session's frames from EPOCH, with a malformed frame after every 10th."""
    stamps = epoch_stamps(seconds_to_ns(session.stamps), session)
    ghost = np.full((25, 4), 0.5, np.float32)
    bad = [lambda t: frame(t, [ghost], model='COCO_18'),
           lambda t: frame(t, [ghost[:17]]),
           lambda t: frame(t, [ghost] * 300),
           lambda t: frame(t, []),
           lambda t: frame(t - NS_PER_S // 2, [ghost])]  # half a second back: out of order
    out = []
    for i, (t, skeletons, ids) in enumerate(zip(stamps, session.frames, session.person_ids)):
        out.append(frame(t, skeletons, ids))
        if i % 10 == 9:
            out.append(bad[(i // 10) % len(bad)](t + 1_000_000))  # 1 ms later
    return stamps, out


def expected_windows(session, stamps):
    """Window ends the core cuts from the refined session with the installed model's durations."""
    refined, joints = PoseRefiner().refine_sequence(session)
    return installed_window_ends(epoch_stamps(refined, session), joints)


def statuses(diagnostics):
    """Last DiagnosticStatus per node name."""
    return {s.name: s for a in diagnostics for s in a.status}


def values(status):
    """The key-values of a DiagnosticStatus as a dict."""
    return {kv.key: kv.value for kv in status.values}


def test_without_speech_model_and_under_bad_input_vision_and_fusion_still_answer(
        domain_id, monkeypatch):
    monkeypatch.delenv('AVAR_FASTTEXT_MODEL', raising=False)
    session = generate_session(4, duration=9.0)
    stamps, messages = stream_with_bad_frames(session)
    expected = expected_windows(session, stamps)
    assert len(expected) >= 3
    with NodeProcess('avar_all_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        activities = probe.collect(Activity, topics.ACTIVITY, qos.RESULTS)
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 50)
        publisher = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS,
                                                qos.SENSOR)
        assert probe.wait_for_subscribers(publisher, timeout=60.0) and probe.wait_for_publishers(
            topics.ACTIVITY), node.output()
        probe.spin_for(0.5)
        probe.publish_paced(publisher, messages, PACE)
        assert probe.spin_until(lambda: len(activities) == len(expected), 10.0), (
            len(activities), len(expected), node.output())
        assert [stamp_to_ns(a.header.stamp) for a in activities] == expected
        assert not any(a.used_audio for a in activities)
        assert all(a.header.frame_id == 'camera' for a in activities)

        def reported():
            last = statuses(diagnostics)
            return (last.keys() >= {'pose_refiner', 'vision_classifier', 'audio_classifier',
                                    'fusion', 'markers'}
                    and values(last['vision_classifier']).get('windows_classified')
                    == str(len(expected)))
        assert probe.spin_until(reported, 5.0), {
            name: values(s) for name, s in statuses(diagnostics).items()}
        probe.spin_for(1.5)  # one more report after the last frame
        last = statuses(diagnostics)
        audio = last['audio_classifier']
        assert audio.level == DiagnosticStatus.ERROR
        assert audio.message.startswith('not started: ') and 'AVAR_FASTTEXT_MODEL' in \
            audio.message
        refiner = values(last['pose_refiner'])
        # best effort on a loaded machine may drop a frame or two on the way, never more
        assert int(refiner['frames_in']) >= 0.98 * len(messages), (refiner, len(messages))
        for reason in ('unknown_model', 'wrong_joint_count', 'too_many_skeletons', 'no_skeleton',
                       'stamp_not_increasing'):
            assert int(refiner[reason]) >= 1, (reason, refiner)
        assert refiner['callback_errors'] == '0'
        assert values(last['vision_classifier'])['windows_classified'] == str(len(expected))
        assert last['fusion'].level != DiagnosticStatus.ERROR
        assert node.alive()
    assert node.process.returncode == 0, node.output()


def test_a_raising_vision_model_leaves_the_refiner_and_speech_running(domain_id, tmp_path):
    model = tmp_path / 'vision_raising.npz'
    save_model(model, random_model('conf1', seed=5))
    header = json.loads(config_path(model).read_text())
    header['n_frames'] = 2 ** 50  # loads, but every prediction raises MemoryError
    config_path(model).write_text(json.dumps(header))
    override = tmp_path / 'vision_override.yaml'
    override.write_text(f'/**/vision_classifier:\n  ros__parameters:\n    model_path: {model}\n')
    session = generate_session(5, duration=6.0)
    stamps = epoch_stamps(seconds_to_ns(session.stamps), session)
    with NodeProcess('avar_all_node', domain_id, PARAMS + ['--params-file', str(override)]) \
            as node, RosProbe(domain_id) as probe:
        refined = probe.collect(SkeletonStamped, topics.REFINED_SKELETON, PROBE_QUEUE)
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 50)
        publisher = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS,
                                                qos.SENSOR)
        assert probe.wait_for_subscribers(publisher, timeout=60.0), node.output()
        probe.spin_for(0.5)
        probe.publish_paced(publisher, [frame(t, s, i) for t, s, i in zip(
            stamps, session.frames, session.person_ids)], PACE)

        def errors():
            vision = statuses(diagnostics).get('vision_classifier')
            return vision is not None and int(values(vision)['callback_errors']) >= 2
        assert probe.spin_until(errors, 5.0), (statuses(diagnostics), node.output())
        assert statuses(diagnostics)['vision_classifier'].level == DiagnosticStatus.ERROR
        assert len(refined) >= 0.8 * len(session)  # the refiner kept answering
        assert statuses(diagnostics)['pose_refiner'].level == DiagnosticStatus.OK
        assert node.alive()
    assert node.process.returncode == 0, node.output()
