"""`ros2 param set` at run time, on every node with tunables: accepted changes take effect.

Refused sets (a bool for a number, a value out of range) change nothing, are counted, and raise
/diagnostics to WARN for 10 s only. sensor_sim has no run-time tunables (all read-only).
"""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import CONFIG, NodeProcess, RosProbe, installed_window_ends, refined_messages
from std_msgs.msg import Bool
from test_speech_node import chunks, connect, Line, PARAMS as SPEECH_PARAMS, T0
from visualization_msgs.msg import MarkerArray

from avar_msgs.msg import (Activity, ActivityProbabilities, SkeletonArray, SkeletonStamped,
                           Transcript)
from avar_ros.core.activities import load_activities, Prediction
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.speech.audio import NS
from avar_ros.core.speech.replay import synthesise_track
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp, probabilities_message
from avar_ros.ros.conversions import skeleton_to_array, stamp_to_ns
from avar_ros.ros.params import REFUSED_HOLD

pytestmark = pytest.mark.ros
EPOCH = 1_765_800_000 * NS_PER_S + 123_456_789  # int ns, December 2026, odd nanoseconds
LABELS = tuple(a.label for a in load_activities())


def value(v) -> ParameterValue:
    """A ParameterValue of the Python value `v` (bool, int, float or str)."""
    if isinstance(v, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=v)
    if isinstance(v, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=v)
    if isinstance(v, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v)


def set_parameter(probe, node, name, v):
    """Set one parameter of `node` through its service; return the SetParametersResult."""
    client = probe.node.create_client(SetParameters, f'/{node}/set_parameters')
    assert probe.spin_until(client.service_is_ready, 30.0), node
    future = client.call_async(SetParameters.Request(parameters=[Parameter(name=name,
                                                                           value=value(v))]))
    assert probe.spin_until(future.done, 10.0)
    return future.result().results[0]


def last_status(diagnostics, name):
    """The newest DiagnosticStatus of node `name`, or None."""
    found = [s for a in diagnostics for s in a.status if s.name == name]
    return found[-1] if found else None


def still_person():
    """One BODY_25 skeleton, every joint detected (confidence 0.9), joints spread over 1 m."""
    joints = np.zeros((25, 4), np.float32)
    joints[:, :3] = np.linspace(0, 1, 75).reshape(25, 3)
    joints[:, 3] = 0.9
    return joints


def test_refiner_takes_a_new_window_and_refuses_a_bool_for_a_float_for_ten_seconds(domain_id):
    person = still_person()
    args = ['--params-file', str(CONFIG / 'pose_refiner.yaml')]
    with NodeProcess('pose_refiner_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        pub = probe.node.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS, qos.SENSOR)
        assert probe.wait_for_subscribers(pub), node.output()

        refused = set_parameter(probe, 'pose_refiner', 'continuity_radius', True)
        assert not refused.successful and 'must be of type float' in refused.reason
        assert set_parameter(probe, 'pose_refiner', 'smoothing_duration', 0.0).successful
        refused_at = probe.node.get_clock().now().nanoseconds * 1e-9
        moving = []
        for i in range(4):
            frame = person.copy()
            frame[:, 0] += 0.01 * i  # with no smoothing the output is the input itself
            moving.append(frame)
            msg = SkeletonArray(model='BODY_25', is_3d=True,
                                skeletons=[array_to_skeleton(frame, 0)])
            msg.header.stamp = ns_to_stamp(EPOCH + seconds_to_ns(i / 30))
            pub.publish(msg)
            probe.spin_for(0.03)
        assert probe.spin_until(lambda: len(out) == 4, 5.0), node.output()
        np.testing.assert_allclose(skeleton_to_array(out[-1].skeleton), moving[-1], atol=1e-6)

        def warned():
            s = last_status(diagnostics, 'pose_refiner')
            return s is not None and s.level == DiagnosticStatus.WARN
        assert probe.spin_until(warned, 4.0)
        status = last_status(diagnostics, 'pose_refiner')
        assert {kv.key: kv.value for kv in status.values}['refused_parameter_sets'] == '1'
        assert 'refused' in status.message

        def ok_again():
            s = last_status(diagnostics, 'pose_refiner')
            return s.level == DiagnosticStatus.OK
        assert probe.spin_until(ok_again, REFUSED_HOLD + 4.0)
        waited = probe.node.get_clock().now().nanoseconds * 1e-9 - refused_at
        assert waited >= REFUSED_HOLD - 1.5, waited
        assert node.alive()


def test_vision_min_frames_change_keeps_the_buffer_and_reject_threshold_applies(domain_id):
    stamps, joints = PoseRefiner().refine_sequence(generate_clip('wipe', seed=3, duration=9.0))
    stamps = stamps - stamps[0] + EPOCH
    expected = installed_window_ends(stamps, joints)
    assert len(expected) >= 2
    args = ['--params-file', str(CONFIG / 'vision_classifier.yaml')]
    with NodeProcess('vision_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(ActivityProbabilities, topics.VISION_PROBABILITIES, qos.RESULTS)
        pub = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        assert probe.wait_for_subscribers(pub), node.output()
        probe.spin_for(0.3)
        messages = refined_messages(stamps, joints)
        half = len(messages) // 2
        probe.publish_paced(pub, messages[:half], 0.01)
        assert not set_parameter(probe, 'vision_classifier', 'reject_threshold',
                                 True).successful
        assert set_parameter(probe, 'vision_classifier', 'min_frames', 4).successful
        assert set_parameter(probe, 'vision_classifier', 'reject_threshold', 1.0).successful
        probe.publish_paced(pub, messages[half:], 0.01)
        assert probe.spin_until(lambda: len(out) == len(expected), 5.0), (len(out), expected)
        late = [r for r in out if stamp_to_ns(r.header.stamp) > stamps[half]]
        assert late and all(r.label == 'unknown' for r in late)  # nothing reaches 1.0
        assert node.alive()


def test_audio_min_similarity_change_applies_to_the_next_utterance(domain_id):
    args = ['--params-file', str(CONFIG / 'audio_classifier.yaml')]
    with NodeProcess('audio_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        pub = probe.node.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
        assert probe.wait_for_subscribers(pub, timeout=40.0), node.output()

        def say(text, end):
            msg = Transcript(text=text, confidence=1.0, start=ns_to_stamp(end - NS_PER_S))
            msg.header.stamp = ns_to_stamp(end)
            pub.publish(msg)

        say('let me carve the bread', EPOCH + NS_PER_S)  # carve: no class verb nor synonym
        assert probe.spin_until(lambda: len(out) == 1, 10.0), node.output()
        assert set_parameter(probe, 'audio_classifier', 'min_similarity', 1.0).successful
        say('let me carve the bread', EPOCH + 2 * NS_PER_S)
        assert probe.spin_until(lambda: len(out) == 2, 10.0), node.output()
        assert out[0].label in LABELS and out[1].label == 'unknown'


def test_fusion_reject_threshold_change_applies_to_the_next_window(domain_id):
    args = ['--params-file', str(CONFIG / 'fusion.yaml')]
    p = np.full(len(LABELS), 0.4 / (len(LABELS) - 1))
    p[LABELS.index('stir')] = 0.6
    with NodeProcess('fusion_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(Activity, topics.ACTIVITY, qos.RESULTS)
        pub = probe.node.create_publisher(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                          qos.RESULTS)
        assert probe.wait_for_subscribers(pub), node.output()

        def window(end):
            prediction = Prediction(LABELS, p, 'stir', 0.6)
            pub.publish(probabilities_message(prediction, end, end - 2 * NS_PER_S, 'vision'))

        window(EPOCH + 2 * NS_PER_S)
        assert probe.spin_until(lambda: len(out) == 1, 10.0), node.output()
        assert set_parameter(probe, 'fusion', 'reject_threshold', 0.99).successful
        window(EPOCH + 4 * NS_PER_S)
        assert probe.spin_until(lambda: len(out) == 2, 10.0), node.output()
        assert out[0].label == 'stir' and out[1].label == 'unknown'


def test_markers_joint_diameter_change_applies_to_the_next_marker_array(domain_id):
    joints = still_person()
    args = ['--params-file', str(CONFIG / 'markers.yaml')]
    with NodeProcess('markers_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(MarkerArray, topics.MARKERS, qos.RESULTS)
        pub = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
        assert probe.wait_for_subscribers(pub) and probe.wait_for_publishers(topics.MARKERS), \
            node.output()
        probe.spin_for(0.3)

        def draw(i):
            msg = SkeletonStamped(is_3d=True, skeleton=array_to_skeleton(joints))
            msg.header.stamp = ns_to_stamp(EPOCH + seconds_to_ns(i / 30))
            msg.header.frame_id = 'camera'
            count = len(out)
            pub.publish(msg)
            assert probe.spin_until(lambda: len(out) == count + 1, 5.0), node.output()
            return {m.ns: m for m in out[-1].markers}['avar/joints'].scale.z

        assert draw(0) == pytest.approx(0.05)
        assert not set_parameter(probe, 'markers', 'joint_diameter', True).successful
        assert set_parameter(probe, 'markers', 'joint_diameter', 0.08).successful
        assert draw(1) == pytest.approx(0.08)
        assert node.alive()


def test_speech_unmuted_at_run_time_hears_the_person_while_the_robot_speaks(domain_id):
    stir, _ = synthesise_track([Line(0.5, 'stir the soup')], 3.0, 16000, snr_db=20)
    wipe, _ = synthesise_track([Line(0.5, 'wipe the table')], 3.0, 16000, snr_db=20)
    second = T0 + 3 * NS
    with NodeProcess('speech_node', domain_id, SPEECH_PARAMS) as node, \
            RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        speaking = probe.node.create_publisher(Bool, topics.ROBOT_SPEAKING, qos.RESULTS)
        assert probe.wait_for_subscribers(speaking, timeout=10.0)
        speaking.publish(Bool(data=True))
        probe.spin_for(0.5)
        probe.publish_paced(pub, chunks(stir, 16000, T0), 0.02)  # muted: the default
        assert not set_parameter(probe, 'speech_recognizer', 'beam_size', True).successful
        assert set_parameter(probe, 'speech_recognizer', 'mute_while_robot_speaks',
                             False).successful
        probe.publish_paced(pub, chunks(wipe, 16000, second), 0.02)  # the robot still speaks
        assert probe.spin_until(lambda: len(out) >= 1, 60.0), node.output()
        probe.spin_for(1.5)
        assert len(out) == 1 and 'wipe' in out[0].text.lower(), [m.text for m in out]
        assert out[0].start.sec * NS + out[0].start.nanosec >= second
        status = last_status(diagnostics, 'speech_recognizer')
        counts = {kv.key: kv.value for kv in status.values}
        assert int(counts['muted_chunks']) >= 25 and counts['refused_parameter_sets'] == '1', \
            counts
        assert node.alive()
