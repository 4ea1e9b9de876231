"""fusion_node as an installed process over Fast DDS, fed timed audio and vision results."""
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from ros_harness import CONFIG, NodeProcess, RosProbe

from avar_msgs.msg import Activity, ActivityProbabilities
from avar_ros.core.activities import load_activities, Prediction
from avar_ros.core.fusion.model import FusionModel, softmax
from avar_ros.ros import qos, topics
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.ros.conversions import probabilities_message, stamp_to_ns

pytestmark = pytest.mark.ros
LABELS = tuple(c.label for c in load_activities(CONFIG / 'activities.yaml'))
PARAMS = ['--params-file', str(CONFIG / 'fusion.yaml')]
EPOCH = 1_780_000_000 * NS_PER_S + 333_333_333  # ns added to every stamp: odd nanoseconds


def result(source, end, start, peak_on, labels=LABELS, p=None, label=None):
    """An ActivityProbabilities of `source` peaked (0.6) on class `peak_on`, or holding `p`.

    `end` and `start` are seconds after EPOCH.
    """
    if p is None:
        p = np.full(len(labels), 0.4 / (len(labels) - 1))
        p[labels.index(peak_on)] = 0.6
    prediction = Prediction(tuple(labels), np.asarray(p), label or peak_on, 0.6)
    return probabilities_message(prediction, EPOCH + seconds_to_ns(end),
                                 EPOCH + seconds_to_ns(start), source)


class Pipeline:
    """The probe's publishers of vision and audio results and collectors of the node's outputs."""

    def __init__(self, probe, node):
        self.probe, self.node = probe, node
        self.activities = probe.collect(Activity, topics.ACTIVITY, qos.RESULTS)
        self.diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
        self.vision = probe.node.create_publisher(ActivityProbabilities,
                                                  topics.VISION_PROBABILITIES, qos.RESULTS)
        self.audio = probe.node.create_publisher(ActivityProbabilities,
                                                 topics.AUDIO_PROBABILITIES, qos.RESULTS)
        assert probe.wait_for_subscribers(self.vision) and probe.wait_for_subscribers(
            self.audio) and probe.wait_for_publishers(topics.ACTIVITY), node.output()

    def send(self, audio=(), vision=()):
        """Publish the audio results, let them arrive, then the vision ones; wait for answers."""
        for msg in audio:
            self.audio.publish(msg)
        self.probe.spin_for(0.3)
        expected = len(self.activities) + len(vision)
        for msg in vision:
            self.vision.publish(msg)
        self.probe.spin_until(lambda: len(self.activities) >= expected, 5.0)

    def status(self, predicate, timeout=4.0) -> DiagnosticStatus:
        """Wait for a /diagnostics status of the fusion node satisfying `predicate`; return it."""
        def found():
            return [s for a in self.diagnostics for s in a.status
                    if s.name == 'fusion' and predicate(s)]
        self.probe.spin_until(found, timeout)
        assert found(), (self.diagnostics[-1:], self.node.output())
        return found()[-1]


def values(status):
    return {kv.key: kv.value for kv in status.values}


@pytest.fixture
def model_file(tmp_path):
    """A fusion model that trusts speech twice as much as vision."""
    model = FusionModel(LABELS, np.full(len(LABELS), 8.0), np.full(len(LABELS), 4.0),
                        info={'trained': True, 'test': 'synthetic'})
    return model, str(model.save(tmp_path / 'fusion_test.npz'))


def test_speech_inside_and_shortly_before_window_is_fused_older_and_later_is_not(
        domain_id, model_file):
    model, path = model_file
    ros_args = PARAMS + ['-p', f'model_path:={path}', '-p', 'audio_memory:=2.0']
    with NodeProcess('fusion_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        pipe = Pipeline(probe, node)
        windows = [(10, 12), (20, 22), (30, 32), (40, 42), (42, 44), (50, 52), (60, 62)]
        audio = [result('audio', 11.0, 10.0, 'cut'),       # inside window 1
                 result('audio', 17.0, 16.0, 'cut'),       # 3 s before window 2: too old
                 result('audio', 28.5, 27.0, 'peel'),      # 1.5 s before window 3
                 result('audio', 29.5, 28.5, 'mix'),       # later one before window 3 wins
                 result('audio', 42.5, 42.0, 'roll'),      # after window 4, inside window 5
                 result('audio', 61.0, 60.0, 'sweep', label='unknown')]  # rejected: not fused
        vision = [result('vision', end, start, 'wipe') for start, end in windows]
        pipe.send(audio, vision)
        out = pipe.activities
        assert len(out) == len(windows), node.output()
        # each answer carries its vision window's stamps, field for field
        assert [(a.header.stamp.sec, a.header.stamp.nanosec) for a in out] == [
            (v.header.stamp.sec, v.header.stamp.nanosec) for v in vision]
        assert [a.vision.window_start for a in out] == [v.window_start for v in vision]
        assert [a.used_audio for a in out] == [True, False, True, False, True, False, False]
        assert [a.audio.label for a in out] == ['cut', '', 'mix', '', 'roll', '', '']
        assert [a.label for a in out] == ['cut', 'wipe', 'mix', 'wipe', 'roll', 'wipe', 'wipe']
        p_v = np.asarray(vision[0].probabilities)
        np.testing.assert_allclose(out[0].probabilities,
                                   model.fuse(p_v, audio[0].probabilities), atol=1e-6)
        np.testing.assert_allclose(out[1].probabilities, model.fuse(p_v), atol=1e-6)
        assert out[1].audio.labels == [] and list(out[1].vision.labels) == list(LABELS)
        assert out[0].confidence == pytest.approx(max(out[0].probabilities), abs=1e-6)
        status = pipe.status(lambda s: values(s).get('activity_out') == str(len(windows)))
        assert status.level == DiagnosticStatus.OK, status
        assert values(status)['fused_with_audio'] == '3'
        assert values(status)['audio_rejected'] == '1'
        assert float(values(status)['processing_ms_median']) < 50.0


def test_mismatched_classes_are_reported_once_and_bad_inputs_survived(domain_id, model_file):
    _, path = model_file
    swapped = (LABELS[1], LABELS[0]) + LABELS[2:]
    ros_args = PARAMS + ['-p', f'model_path:={path}', '-p', 'reject_threshold:=0.99']
    with NodeProcess('fusion_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        pipe = Pipeline(probe, node)
        bad = [[0.5] * 3, [float('nan')] + [0.0] * 6, [1.5, -0.5] + [0.0] * 5, [0.1] * 7]
        audio = ([result('audio', 11.0 + i, 10.0, 'cut', labels=swapped) for i in range(3)]
                 + [result('audio', 11.0, 10.0, 'cut', p=p) for p in bad])
        vision = ([result('vision', 12.0 + i, 10.0, 'wipe', labels=swapped) for i in range(3)]
                  + [result('vision', 12.0, 10.0, 'wipe', p=p) for p in bad]
                  + [result('vision', 12.0, 10.0, 'wipe')])
        pipe.send(audio, vision)
        assert probe.spin_until(lambda: pipe.activities, 5.0), node.output()
        probe.spin_for(0.3)
        assert len(pipe.activities) == 1, 'mismatched and invalid vision results are dropped'
        answer = pipe.activities[0]
        assert not answer.used_audio and answer.label == 'unknown'  # below reject_threshold
        status = pipe.status(lambda s: values(s).get('vision_invalid') == '4')
        assert status.level == DiagnosticStatus.ERROR
        counts = values(status)
        assert (counts['vision_class_mismatch'], counts['audio_class_mismatch']) == ('3', '3')
        assert counts['audio_invalid'] == '4'
        log = node.output()
        assert log.count('vision classes') == 1 and log.count('audio classes') == 1, log
        assert node.alive()


def test_missing_model_falls_back_to_unit_weights_visibly(domain_id, tmp_path):
    ros_args = PARAMS + ['-p', f'model_path:={tmp_path / "missing.npz"}']
    with NodeProcess('fusion_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        pipe = Pipeline(probe, node)
        vision = result('vision', 5.0, 3.0, 'stir')
        pipe.send(vision=[vision])
        assert len(pipe.activities) == 1, node.output()
        np.testing.assert_allclose(pipe.activities[0].probabilities,
                                   softmax(np.asarray(vision.probabilities)), atol=1e-6)
        assert pipe.activities[0].label == 'stir'
        status = pipe.status(lambda s: True)
        assert status.level == DiagnosticStatus.WARN and 'fallback unit weights' in status.message
        assert 'UNTRAINED unit weights' in node.output()


def test_installed_default_model_is_used_without_model_path(domain_id):
    default = FusionModel.load(CONFIG.parent / 'models' / 'fusion_default.npz', LABELS, LABELS)
    with NodeProcess('fusion_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        pipe = Pipeline(probe, node)
        vision = result('vision', 5.0, 3.0, 'roll')
        pipe.send(vision=[vision])
        assert len(pipe.activities) == 1, node.output()
        np.testing.assert_allclose(pipe.activities[0].probabilities,
                                   default.fuse(np.asarray(vision.probabilities)), atol=1e-6)
        status = pipe.status(lambda s: True)
        assert status.level == DiagnosticStatus.OK and values(status)['model'] == 'trained'


def test_late_audio_inside_the_window_is_fused_within_audio_grace_and_not_after(
        domain_id, model_file):
    grace = 1.5
    _, path = model_file
    ros_args = PARAMS + ['-p', f'model_path:={path}', '-p', f'audio_grace:={grace}']
    with NodeProcess('fusion_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        pipe = Pipeline(probe, node)
        out = pipe.activities
        # 1: the utterance ended inside the window and arrives 0.3 s after its vision result.
        pipe.vision.publish(result('vision', 12.0, 10.0, 'wipe'))
        probe.spin_for(0.3)
        pipe.audio.publish(result('audio', 11.5, 10.5, 'cut'))
        assert probe.spin_until(lambda: len(out) == 1, grace + 5.0), node.output()
        assert out[0].used_audio and out[0].label == 'cut'
        # 2: it arrives after the grace period: the window is answered from vision alone.
        pipe.vision.publish(result('vision', 22.0, 20.0, 'wipe'))
        assert probe.spin_until(lambda: len(out) == 2, grace + 5.0), node.output()
        pipe.audio.publish(result('audio', 21.5, 20.5, 'cut'))
        probe.spin_for(0.5)
        assert len(out) == 2 and not out[1].used_audio and out[1].label == 'wipe'
        # 3: an utterance that ended after the window shows nothing more is coming: no wait.
        pipe.vision.publish(result('vision', 32.0, 30.0, 'wipe'))
        probe.spin_for(0.2)
        sent = time.monotonic()
        pipe.audio.publish(result('audio', 32.5, 32.2, 'peel'))
        assert probe.spin_until(lambda: len(out) == 3, grace + 5.0), node.output()
        assert time.monotonic() - sent < grace - 0.2 and not out[2].used_audio
        assert [stamp_to_ns(a.header.stamp) - EPOCH for a in out] == [
            seconds_to_ns(t) for t in (12, 22, 32)]
