"""pose_refiner_node as an installed process over Fast DDS, judged by what crosses the wire."""
import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import SkeletonArray, SkeletonStamped
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, sec_to_stamp, skeleton_to_array

pytestmark = pytest.mark.ros
PACE = 0.02  # seconds between published frames
PARAMS = ['--params-file', str(CONFIG / 'pose_refiner.yaml')]
FEET = list(range(19, 25)) + [11, 14]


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
    """A SkeletonArray stamped t seconds."""
    msg = SkeletonArray(model=model, is_3d=True)
    msg.header.stamp = sec_to_stamp(t)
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
        ts = [1000.0 + i / 30 for i in range(8)]
        probe.publish_paced(pub, [frame(t, [ghost(), person(t)]) for t in ts], PACE)
        assert probe.spin_until(lambda: len(out) == 8, 5.0), (len(out), node.output())
        for i, msg in enumerate(out):
            assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (
                sec_to_stamp(ts[i]).sec, sec_to_stamp(ts[i]).nanosec)
            assert msg.header.frame_id == 'head_camera' and msg.is_3d
            assert msg.skeleton.person_id == 1
            np.testing.assert_allclose(skeleton_to_array(msg.skeleton), expected(ts[:i + 1]),
                                       atol=1e-5)

        nan_person = person(2000.0)
        nan_person[:, 0] = math.nan
        negative = ghost()
        negative[:, 3] = -1.0
        bad = [frame(ts[-1] - 1.0, [person(ts[-1])]),  # stamp going backwards
               frame(1001.0, [person(1001.0)], model='COCO_18'),
               frame(1001.1, [person(1001.1)[:17]]),  # wrong keypoint count
               frame(1001.2, [nan_person, negative]),
               frame(1001.3, [ghost()] * 300),
               frame(1001.4, [])]
        probe.publish_paced(pub, bad, PACE)
        probe.spin_for(0.5)
        assert node.alive(), node.output()
        assert len(out) == 8, [m.header.stamp for m in out[8:]]

        ts2 = [1002.0 + i / 30 for i in range(6)]
        probe.publish_paced(pub, [frame(t, [person(t), ghost()]) for t in ts2], PACE)
        assert probe.spin_until(lambda: len(out) == 14, 5.0), node.output()
        # the gap of more than max_gap (1 s) restarted the smoothing window
        np.testing.assert_allclose(skeleton_to_array(out[-1].skeleton), expected(ts2), atol=1e-5)
        assert out[-1].skeleton.person_id == 0

        assert probe.spin_until(lambda: any(_counter(d, 'frames_in') == 20 for d in diagnostics),
                                4.0), node.output()
        last = diagnostics[-1]
        for reason in ('stamp_not_increasing', 'unknown_model', 'wrong_joint_count',
                       'too_many_skeletons', 'no_skeleton', 'non_finite_joint'):
            assert _counter(last, reason) >= 1, reason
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
        assert 'invalid parameter smoothing_duration=-1.0: must be >= 0.0' in node.output()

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
