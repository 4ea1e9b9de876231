"""pose_refiner_node as an installed process over Fast DDS, judged by what crosses the wire."""
import math
import signal

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import SkeletonArray, SkeletonStamped
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.nodes import PIPELINE
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp, skeleton_to_array

pytestmark = pytest.mark.ros
PACE = 0.02  # seconds between published frames
PARAMS = ['--params-file', str(CONFIG / 'pose_refiner.yaml')]
FEET = list(range(19, 25)) + [11, 14]
EPOCH = 1_780_000_000 * NS_PER_S + 987_654_321  # ns added to every stamp: odd nanoseconds


def stamp(t):
    """The frame stamp at t seconds after EPOCH (builtin_interfaces/Time)."""
    return ns_to_stamp(EPOCH + seconds_to_ns(t))


def person(t):
    """The real person at time t: moving right, sure joints, feet behind the table."""
    s = np.zeros((25, 4), np.float32)
    s[:, 0] = np.linspace(-0.3, 0.3, 25) + 0.1 * t
    s[:, 1] = np.linspace(-0.8, 0.6, 25)
    s[:, 2] = 2.0
    s[:, 3] = 0.8
    s[FEET] = 0.0
    return s


def ghost():
    """A ghost on a bottle: every joint detected, one very unsure (min confidence 0.03 > 0)."""
    s = np.zeros((25, 4), np.float32)
    s[:, :3] = (1.2, 0.1, 2.6)
    s[:, 3] = 0.9
    s[6, 3] = 0.03
    return s


def frame(t, skeletons, model='BODY_25'):
    """A SkeletonArray stamped t seconds after EPOCH."""
    msg = SkeletonArray(model=model, is_3d=True)
    msg.header.stamp = stamp(t)
    msg.header.frame_id = 'head_camera'
    msg.skeletons = [array_to_skeleton(s, i) for i, s in enumerate(skeletons)]
    return msg


def expected(ts, window=5):
    """Algorithm 3 by hand over the last `window` frames of the person (feet never detected)."""
    frames = np.stack([person(t) for t in ts[-window:]])
    out = np.zeros((25, 4), np.float32)
    out[:, :3] = frames[..., :3].mean(axis=0)
    out[:, 3] = frames[..., 3].mean(axis=0)
    out[FEET] = 0.0
    return out


def test_refiner_node_selects_smooths_and_survives_bad_frames(domain_id):
    with NodeProcess('pose_refiner_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out = probe.collect(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        pub = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS, qos.SENSOR)
        assert probe.wait_for_subscribers(pub) and probe.wait_for_publishers(
            topics.REFINED_SKELETON), node.output()
        probe.spin_for(0.5)
        ts = [i / 30 for i in range(8)]
        probe.publish_paced(pub, [frame(t, [ghost(), person(t)]) for t in ts], PACE)
        assert probe.spin_until(lambda: len(out) == 8, 5.0), (len(out), node.output())
        for i, msg in enumerate(out):
            assert msg.header.stamp == stamp(ts[i])
            assert msg.header.frame_id == 'head_camera' and msg.is_3d
            assert msg.skeleton.person_id == 1
            np.testing.assert_allclose(skeleton_to_array(msg.skeleton), expected(ts[:i + 1]),
                                       atol=1e-5)

        nan_person = person(2000.0)
        nan_person[:, 0] = math.nan
        negative = ghost()
        negative[:, 3] = -1.0
        bad = [frame(ts[-1] - 1.0, [person(ts[-1])]),  # stamp going backwards
               frame(1.0, [person(1.0)], model='COCO_18'),
               frame(1.1, [person(1.1)[:17]]),  # wrong keypoint count
               frame(1.2, [nan_person, negative]),
               frame(1.3, [ghost()] * 300),
               frame(1.4, [])]
        probe.publish_paced(pub, bad, PACE)
        # wait until the node has seen them all, then check that none gave output
        assert probe.spin_until(lambda: any(_counter(d, 'frames_in') == 14
                                            for d in diagnostics), 4.0), node.output()
        assert node.alive(), node.output()
        assert len(out) == 8, [m.header.stamp for m in out[8:]]

        ts2 = [2.0 + i / 30 for i in range(6)]
        probe.publish_paced(pub, [frame(t, [person(t), ghost()]) for t in ts2], PACE)
        assert probe.spin_until(lambda: len(out) == 14, 5.0), node.output()
        # the gap of more than max_gap (1 s) restarted the smoothing window
        np.testing.assert_allclose(skeleton_to_array(out[-1].skeleton), expected(ts2), atol=1e-5)
        assert out[-1].skeleton.person_id == 0

        assert probe.spin_until(lambda: any(_counter(d, 'frames_in') == 20 for d in diagnostics),
                                4.0), node.output()
        last = diagnostics[-1]
        # the 17-keypoint frame counts as a repair (skeleton dropped) and as the frame's
        # rejection; bad joints count one by one (25 NaN, 25 negative confidences)
        counts = {'stamp_not_increasing': 1, 'unknown_model': 1, 'wrong_joint_count': 2,
                  'too_many_skeletons': 1, 'no_skeleton': 1, 'non_finite_joint': 25,
                  'negative_confidence': 25}
        assert {k: _counter(last, k) for k in counts} == counts
        assert _counter(last, 'time_jumped_back') == 0  # 1 s back is not more than max_gap
        assert _counter(last, 'callback_errors') == 0
        assert 'processing_ms_median' in {kv.key for kv in last.status[0].values}
        assert 'unknown_model' in node.output()
        assert node.alive()
    assert node.process.returncode == 0


def test_invalid_parameter_is_refused_with_a_reason(domain_id):
    ros_args = PARAMS + ['-p', 'smoothing_duration:=-1.0']
    with NodeProcess('pose_refiner_node', domain_id, ros_args) as node, \
            RosProbe(domain_id) as probe:
        client = probe.node.create_client(SetParameters, '/pose_refiner/set_parameters')
        assert probe.spin_until(client.service_is_ready, 15.0), node.output()
        refused = 'invalid parameter smoothing_duration=-1.0: must be >= 0.0'
        # the log line can reach the pipe a moment after the service is ready
        assert probe.spin_until(lambda: refused in node.output(), 10.0), node.output()

        request = SetParameters.Request(parameters=[Parameter(
            name='selection', value=ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                   string_value='tallest'))])
        future = client.call_async(request)
        assert probe.spin_until(future.done, 10.0)
        result = future.result().results[0]
        assert not result.successful
        assert "must be one of ['thesis', 'robust']" in result.reason

        out = probe.collect(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        pub = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS, qos.SENSOR)
        assert probe.wait_for_subscribers(pub)
        probe.spin_for(0.3)
        ts = [5.0 + i / 30 for i in range(6)]
        probe.publish_paced(pub, [frame(t, [person(t)]) for t in ts], PACE)
        assert probe.spin_until(lambda: len(out) == 6, 5.0), node.output()
        # the default window of 5 is in force
        np.testing.assert_allclose(skeleton_to_array(out[-1].skeleton), expected(ts, 5),
                                   atol=1e-5)
        assert node.alive()


def _counter(array: DiagnosticArray, key: str) -> int:
    values = {kv.key: kv.value for s in array.status for kv in s.values}
    return int(values.get(key, 0))


@pytest.mark.parametrize('exe', ['pose_refiner_node', 'vision_node', 'audio_node', 'fusion_node'])
def test_sigterm_ends_the_node_cleanly(domain_id, exe):
    yaml = dict(PIPELINE)[exe]
    with NodeProcess(exe, domain_id, ['--params-file', str(CONFIG / yaml)]) as node, \
            RosProbe(domain_id) as probe:
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        assert probe.spin_until(lambda: diagnostics, 60.0), node.output()
        node.process.send_signal(signal.SIGTERM)
        assert node.process.wait(10.0) == 0, node.output()
    assert 'Traceback' not in node.output(), node.output()


def test_a_refiner_restarted_mid_stream_answers_the_rest_of_it(domain_id):
    ts = [i / 30 for i in range(20)]
    with RosProbe(domain_id) as probe:
        out = probe.collect(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        pub = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS, qos.SENSOR)
        for part in (ts[:10], ts[10:]):
            with NodeProcess('pose_refiner_node', domain_id, PARAMS) as node:
                assert probe.spin_until(lambda: pub.get_subscription_count() == 1, 15.0)
                probe.spin_for(0.3)
                probe.publish_paced(pub, [frame(t, [person(t)]) for t in part], PACE)
                assert probe.spin_until(lambda: len(out) == ts.index(part[-1]) + 1, 5.0), \
                    node.output()
                if part is ts[:10]:
                    node.process.kill()  # no clean exit: a crash
                    node.process.wait()
            assert probe.spin_until(lambda: pub.get_subscription_count() == 0, 15.0)
        assert [m.header.stamp for m in out] == [stamp(t) for t in ts]
        # the new process starts its smoothing window afresh at the first frame it sees
        np.testing.assert_allclose(skeleton_to_array(out[10].skeleton), expected([ts[10]]),
                                   atol=1e-5)
        np.testing.assert_allclose(skeleton_to_array(out[-1].skeleton), expected(ts[10:]),
                                   atol=1e-5)
