"""/avar/enroll and /avar/activities over real DDS.

vision_node, fusion_node and audio_node learn a class from a span of streamed skeletons, keep it
after a restart, and refuse bad requests.
"""
import json
import os

import pytest
from ros_harness import CONFIG, NodeProcess, ROOT, RosProbe

from avar_msgs.msg import Activity, ActivityProbabilities, ActivitySet, SkeletonStamped, Transcript
from avar_msgs.srv import Enroll
from avar_ros.core.data.synthetic import generate_clip, generate_clips, UNKNOWN_FIT_TYPES
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.enrollment import calibrate
from avar_ros.ros import qos, topics
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp

pytestmark = pytest.mark.ros
PACE = 0.005  # s between published skeletons (the stamps drive the windows)
START = 100.0  # s, stamp of the first streamed frame
NEW = 'wave'  # a SYNTHETIC non-kitchen motion the model lacks


@pytest.fixture(scope='module')
def model_path(tmp_path_factory):
    """The default model with an open-set head fitted on a few SYNTHETIC clips."""
    classifier = VisionClassifier.load(ROOT / 'models' / 'vision_default.npz')
    fitted = calibrate(classifier, generate_clips(classifier.classes, 4, 11),
                       generate_clips(UNKNOWN_FIT_TYPES, 2, 12))
    return fitted.save(tmp_path_factory.mktemp('enroll') / 'vision.npz')


@pytest.fixture(scope='module')
def stream():
    """Refined SYNTHETIC frames of 8 s of waving, restamped (int ns) from START."""
    stamps, joints = PoseRefiner().refine_sequence(generate_clip(NEW, 21, duration=8.0))
    return stamps - stamps[0] + seconds_to_ns(START), joints


def messages(stamps, joints, offset=0.0):
    """Return the SkeletonStamped messages of a refined stream, shifted by `offset` seconds."""
    out = []
    for t, j in zip(stamps, joints):
        msg = SkeletonStamped(is_3d=True, skeleton=array_to_skeleton(j))
        msg.header.stamp = ns_to_stamp(int(t) + seconds_to_ns(offset))
        out.append(msg)
    return out


def call(probe, client, label, start, end, verb='wave'):
    """Call /avar/enroll and return the response."""
    request = Enroll.Request(label=label, verb=verb, start=ns_to_stamp(seconds_to_ns(start)),
                             end=ns_to_stamp(seconds_to_ns(end)))
    future = client.call_async(request)
    assert probe.spin_until(future.done, 30.0), 'no answer from /avar/enroll'
    return future.result()


def vision_args(model_path, enrolled):
    return ['--params-file', str(CONFIG / 'vision_classifier.yaml'), '-p',
            f'model_path:={model_path}', '-p', f'enrolled_model_path:={enrolled}', '-p',
            'hop:=1.0']


def connect(probe, vision):
    """Collect the latched class sets, make the skeleton publisher and the enrol client.

    Returns (class_sets, publisher, client) once the service is ready and a class set arrived.
    """
    class_sets = probe.collect(ActivitySet, topics.ACTIVITIES, qos.LATCHED)
    publisher = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
    client = probe.node.create_client(Enroll, topics.ENROLL)
    assert probe.spin_until(lambda: client.service_is_ready() and class_sets, 30.0), \
        vision.output()
    return class_sets, publisher, client


def test_enrolled_class_reaches_vision_and_fusion_and_survives_a_restart(
        domain_id, model_path, stream, tmp_path):
    stamps, joints = stream
    enrolled = tmp_path / 'enrolled.npz'
    fusion_args = ['--params-file', str(CONFIG / 'fusion.yaml')]
    with NodeProcess('vision_node', domain_id, vision_args(model_path, enrolled)) as vision, \
            NodeProcess('fusion_node', domain_id, fusion_args) as fusion, \
            RosProbe(domain_id) as probe:
        results = probe.collect(ActivityProbabilities, topics.VISION_PROBABILITIES, qos.RESULTS)
        answers = probe.collect(Activity, topics.ACTIVITY, qos.RESULTS)
        class_sets, publisher, client = connect(probe, vision)
        base = list(class_sets[-1].labels)
        assert NEW not in base and list(class_sets[-1].verbs)[:len(base)] == base
        assert probe.wait_for_subscribers(publisher) and probe.spin_until(
            lambda: probe.node.count_subscribers(topics.VISION_PROBABILITIES) >= 2, 15.0)
        probe.publish_paced(publisher, messages(stamps, joints), PACE)
        assert probe.spin_until(lambda: len(results) >= 2, 10.0), vision.output()
        assert all(NEW not in r.labels for r in results)

        response = call(probe, client, NEW, START + 0.5, START + 7.5)
        assert response.success, response.message
        assert response.windows >= 5
        assert probe.spin_until(lambda: NEW in class_sets[-1].labels, 10.0)
        assert list(class_sets[-1].labels) == base + [NEW]
        assert class_sets[-1].verbs[-1] == 'wave'
        assert enrolled.is_file() and enrolled.with_suffix('.json').is_file()

        before = len(results)
        probe.publish_paced(publisher, messages(stamps, joints, 10.0), PACE)
        assert probe.spin_until(lambda: len(results) >= before + 2, 10.0), vision.output()
        after = results[before:]
        assert all(list(r.labels) == base + [NEW] for r in after)
        assert any(r.label == NEW for r in after), [(r.label, r.confidence) for r in after]
        assert probe.spin_until(lambda: any(a.label == NEW for a in answers), 10.0), \
            ([a.label for a in answers], fusion.output())
        assert list(answers[-1].labels) == base + [NEW]
        vision.stop()

    with NodeProcess('vision_node', domain_id, vision_args(model_path, enrolled)) as vision, \
            RosProbe(domain_id, 'probe_after_restart') as probe:
        class_sets = probe.collect(ActivitySet, topics.ACTIVITIES, qos.LATCHED)
        assert probe.spin_until(lambda: class_sets, 30.0), vision.output()
        assert list(class_sets[-1].labels) == base + [NEW]


def test_bad_requests_are_refused_with_their_reason_and_change_nothing(
        domain_id, model_path, stream, tmp_path):
    stamps, joints = stream
    enrolled = tmp_path / 'enrolled.npz'
    with NodeProcess('vision_node', domain_id, vision_args(model_path, enrolled)) as vision, \
            RosProbe(domain_id) as probe:
        class_sets, publisher, client = connect(probe, vision)
        assert 'no skeletons buffered' in call(probe, client, NEW, START, START + 2).message
        assert probe.wait_for_subscribers(publisher)
        probe.publish_paced(publisher, messages(stamps, joints), PACE)
        end = stamps[-1] / NS_PER_S
        assert probe.spin_until(lambda: 'buffer' in call(probe, client, NEW, end + 5,
                                                         end + 6).message, 10.0)
        cases = {
            '': 'label is empty',
            'cut': "label 'cut' already exists",
            'before': 'is before start',
            'outside': 'lies outside the buffer',
            'few': 'frames in the span, need at least 8',
        }
        spans = {'before': (START + 3, START + 1), 'outside': (START - 20, START + 1),
                 'few': (START + 1, START + 1.1)}
        for label, reason in cases.items():
            start, stop = spans.get(label, (START + 1, START + 4))
            response = call(probe, client, label if label not in spans else NEW, start, stop)
            assert not response.success and reason in response.message, (label, response.message)
            assert response.windows == 0
        probe.spin_for(0.5)
        assert NEW not in class_sets[-1].labels and len(class_sets) == 1
        assert not enrolled.exists()


def test_skeletons_keep_flowing_while_an_enrolment_is_saved(
        domain_id, model_path, stream, tmp_path):
    """The enrolment's model file is a FIFO: its save blocks until the test reads it."""
    stamps, joints = stream
    enrolled = tmp_path / 'enrolled.npz'
    os.mkfifo(enrolled.with_suffix('.json'))
    with NodeProcess('vision_node', domain_id, vision_args(model_path, enrolled)) as vision, \
            RosProbe(domain_id) as probe:
        results = probe.collect(ActivityProbabilities, topics.VISION_PROBABILITIES, qos.RESULTS)
        class_sets, publisher, client = connect(probe, vision)
        assert probe.wait_for_subscribers(publisher)
        probe.publish_paced(publisher, messages(stamps, joints), PACE)
        assert probe.spin_until(lambda: len(results) >= 2, 10.0), vision.output()
        future = client.call_async(Enroll.Request(
            label=NEW, verb='wave', start=ns_to_stamp(seconds_to_ns(START + 0.5)),
            end=ns_to_stamp(seconds_to_ns(START + 7.5))))
        before = len(results)
        probe.publish_paced(publisher, messages(stamps, joints, 10.0), PACE)
        assert probe.spin_until(lambda: len(results) >= before + 4, 10.0), vision.output()
        assert not future.done()  # still blocked in the save, yet windows were classified
        assert all(NEW not in r.labels for r in results)
        with open(enrolled.with_suffix('.json')) as fifo:
            header = json.loads(fifo.read())
        assert probe.spin_until(future.done, 30.0), vision.output()
        assert future.result().success, future.result().message
        assert header['open_set']['enrolled'][0]['label'] == NEW
        assert probe.spin_until(lambda: NEW in class_sets[-1].labels, 10.0)


@pytest.mark.skipif(not os.environ.get('AVAR_FASTTEXT_MODEL'),
                    reason='needs the fastText model built by scripts/setup.sh')
def test_audio_node_names_the_verb_of_an_enrolled_class(domain_id):
    args = ['--params-file', str(CONFIG / 'audio_classifier.yaml')]
    with NodeProcess('audio_node', domain_id, args) as audio, RosProbe(domain_id) as probe:
        results = probe.collect(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        class_set = probe.node.create_publisher(ActivitySet, topics.ACTIVITIES, qos.LATCHED)
        transcripts = probe.node.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT,
                                                  qos.RESULTS)
        labels = ['sweep', 'wipe', 'cut', 'stir', 'roll', 'mix', 'peel', 'wash_up']
        class_set.publish(ActivitySet(labels=labels, verbs=labels[:7] + ['wash'],
                                      synonyms=[''] * 7 + ['rinse']))
        assert probe.wait_for_subscribers(transcripts, timeout=60.0), audio.output()
        assert probe.spin_until(lambda: 'classes now' in audio.output(), 60.0), audio.output()
        transcripts.publish(Transcript(text='now I wash the dishes', confidence=1.0))
        assert probe.spin_until(lambda: results, 20.0), audio.output()
        assert list(results[-1].labels) == labels and results[-1].label == 'wash_up'
