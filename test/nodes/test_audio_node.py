"""audio_node as an installed process over Fast DDS, judged by what crosses the wire."""
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.serialization import serialize_message
from ros_harness import CONFIG, NodeProcess, RosProbe
from std_msgs.msg import String

from avar_msgs.msg import ActivityProbabilities, Transcript
from avar_ros.core.activities import load_activities
from avar_ros.ros import qos, topics
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.ros.conversions import ns_to_stamp, stamp_to_ns

pytestmark = pytest.mark.ros
PARAMS = ['--params-file', str(CONFIG / 'audio_classifier.yaml')]
LABELS = [a.label for a in load_activities()]
EPOCH = 1_780_000_000 * NS_PER_S + 555_555_555  # ns added to every stamp: odd nanoseconds


def at(t):
    """(sec, nanosec) of the stamp t seconds after EPOCH."""
    stamp = ns_to_stamp(EPOCH + seconds_to_ns(t))
    return stamp.sec, stamp.nanosec


def fields(stamp):
    """(sec, nanosec) of a builtin_interfaces/Time."""
    return stamp.sec, stamp.nanosec


def transcript(text, start, end):
    """A Transcript of `text` spoken from `start` to `end` seconds after EPOCH."""
    msg = Transcript(text=text, confidence=1.0, start=ns_to_stamp(EPOCH + seconds_to_ns(start)))
    msg.header.stamp = ns_to_stamp(EPOCH + seconds_to_ns(end))
    return msg


def invalid_utf8_transcript(start, end) -> bytes:
    """A serialised Transcript whose text holds the bytes ff fe, which are no UTF-8."""
    raw = serialize_message(transcript('let me XX wipe the table', start, end))
    return raw.replace(b'XX', b'\xff\xfe')


def connect(probe, node, out_topic=topics.AUDIO_PROBABILITIES):
    """Return (probabilities received, diagnostics received, transcript publisher) once matched."""
    out = probe.collect(ActivityProbabilities, out_topic, qos.RESULTS)
    diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
    pub = probe.node.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
    assert probe.wait_for_subscribers(pub, timeout=40.0), node.output()
    assert probe.wait_for_publishers(out_topic, timeout=10.0), node.output()
    return out, diagnostics, pub


def counters(diagnostics):
    """The key-values of the newest audio_classifier status."""
    status = [s for a in diagnostics for s in a.status if s.name == 'audio_classifier'][-1]
    return {kv.key: kv.value for kv in status.values}


def test_node_publishes_probabilities_stamped_with_the_utterance(domain_id):
    with NodeProcess('audio_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        pub.publish(transcript('I am going to sweep the kitchen', 100.25, 101.5))
        pub.publish(transcript('let me chop the onions', 102.0, 103.0))
        assert probe.spin_until(lambda: len(out) == 2, 10.0), node.output()
        sweep, cut = out
        assert sweep.source == 'audio' and list(sweep.labels) == LABELS
        assert sweep.label == 'sweep' and cut.label == 'cut'
        assert fields(sweep.header.stamp) == at(101.5)
        assert fields(sweep.window_start) == at(100.25)
        assert fields(cut.header.stamp) == at(103.0) and fields(cut.window_start) == at(102.0)
        assert sum(sweep.probabilities) == pytest.approx(1.0, abs=1e-5)
        assert sweep.confidence == pytest.approx(max(sweep.probabilities))
        assert probe.spin_until(lambda: diagnostics and counters(diagnostics).get(
            'published') == '2', 5.0)
        assert float(counters(diagnostics)['processing_ms_median']) > 0.0
        maps = Path(f'/proc/{node.process.pid}/maps').read_text()
        assert 'libtorch' not in maps  # the node must not load torch
        assert 'matrix.npy' in maps  # the 8-bit vectors are memory-mapped, not loaded


def test_node_survives_bad_transcripts_and_publishes_only_evidence(domain_id):
    bad = ['', '   \n', '\U0001F373\U0001F44D\U0001F525', 'Ich schneide die Zwiebeln',
           'where is the salt']
    with NodeProcess('audio_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        for i, text in enumerate(bad):
            pub.publish(transcript(text, 10.0 + i, 10.5 + i))
        pub.publish(transcript('let me peel the apple ' + 'blah ' * 200_000, 20.0, 21.0))
        pub.publish(invalid_utf8_transcript(22.0, 23.0))
        pub.publish(transcript('I am reading the newspaper', 24.0, 25.0))
        pub.publish(transcript('stir the soup', 26.0, 27.0))
        assert probe.spin_until(lambda: len(out) == 4, 15.0), node.output()
        assert [m.label for m in out] == ['peel', 'wipe', 'unknown', 'stir']
        assert [fields(m.header.stamp) for m in out] == [at(t) for t in (21.0, 23.0, 25.0, 27.0)]
        probe.spin_for(1.5)
        assert len(out) == 4 and node.alive(), node.output()
        c = counters(diagnostics)
        assert c['utterances'] == '9' and c['no_output_empty'] == '2'
        assert c['no_output_no_words'] == c['no_output_not_english'] == '1'
        assert c['no_output_no_verb'] == '1' and c['unknown'] == '1'
        assert c['truncated'] == c['invalid_utf8'] == '1'


def test_plain_text_topic_is_stamped_with_its_receive_time(domain_id):
    ros_args = PARAMS + ['-p', 'text_topic_enabled:=true']
    with NodeProcess('audio_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        out = probe.collect(ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        pub = probe.node.create_publisher(String, topics.SPEECH_TEXT, qos.RESULTS)
        assert probe.wait_for_subscribers(pub, timeout=40.0), node.output()
        sent = time.time()
        pub.publish(String(data='now I roll the dough'))
        assert probe.spin_until(lambda: len(out) == 1, 10.0), node.output()
        assert out[0].label == 'roll'
        assert stamp_to_ns(out[0].header.stamp) * 1e-9 == pytest.approx(sent, abs=2.0)
        assert out[0].window_start == out[0].header.stamp


def test_temperature_comes_from_the_fusion_model_and_confidence_weighs_the_answer(
        domain_id, tmp_path):
    from avar_ros.core.fusion.model import FusionModel
    from avar_ros.nodes.audio_node import PARAMETERS
    assert 'temperature' not in {p.name for p in PARAMETERS}
    path = FusionModel.unit(LABELS).save(tmp_path / 'fusion.npz')
    FusionModel(LABELS, [1.0] * len(LABELS), [1.0] * len(LABELS), 0.005).save(path)
    ros_args = PARAMS + ['-p', f'fusion_model_path:={path}']
    with NodeProcess('audio_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        for i, confidence in enumerate((1.0, 0.5, float('nan'))):
            msg = transcript('stir the soup', 10.0 + i, 10.5 + i)
            msg.confidence = confidence
            pub.publish(msg)
        assert probe.spin_until(lambda: len(out) == 3, 10.0), node.output()
        sure, unsure, unknown = (np.asarray(m.probabilities) for m in out)
        assert sure.max() > 0.99  # T = 0.005 from the file: nearly one-hot
        np.testing.assert_allclose(unsure, 0.5 * sure + 0.5 / len(LABELS), atol=1e-6)
        np.testing.assert_allclose(unknown, sure, atol=1e-6)
        assert [m.label for m in out] == ['stir'] * 3
        assert probe.spin_until(lambda: diagnostics and counters(diagnostics).get(
            'invalid_confidence') == '1', 5.0), node.output()
        assert counters(diagnostics)['temperature'] == '0.005'


def test_unlisted_verbs_and_tools_name_activities_but_handing_a_tool_does_not(domain_id):
    with NodeProcess('audio_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        lines = ['I will julienne the carrots', 'let me use the rolling pin on the dough',
                 'pass me the peeler', "I'm busy with the broom"]
        for i, text in enumerate(lines):
            pub.publish(transcript(text, 10.0 + i, 10.5 + i))
        assert probe.spin_until(lambda: len(out) == 4, 10.0), node.output()
        assert [m.label for m in out] == ['cut', 'roll', 'unknown', 'sweep']
        assert probe.spin_until(lambda: diagnostics and counters(diagnostics).get(
            'decided_by_tool_or_object') == '2', 5.0), node.output()


def test_a_new_class_list_is_served_at_once_while_its_wordnet_cues_build(domain_id, tmp_path):
    activities = tmp_path / 'activities.yaml'
    activities.write_text('activities:\n  - {label: sweep, verb: sweep}\n'
                          '  - {label: cut, verb: cut, synonyms: [chop]}\n')
    ros_args = PARAMS + ['-p', f'activities_file:={activities}']
    with NodeProcess('audio_node', domain_id, ros_args) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        pub.publish(transcript('I am sweeping the floor', 10.0, 11.0))
        assert probe.spin_until(lambda: len(out) == 1, 10.0), node.output()
        assert out[0].label == 'sweep' and list(out[0].labels) == ['sweep', 'cut']
        assert probe.spin_until(lambda: diagnostics, 5.0)
        assert counters(diagnostics)['wordnet_cues'] in ('building', 'ready')


def test_missing_model_ends_the_node_with_a_message_naming_it(domain_id, tmp_path):
    missing = tmp_path / 'no_such_model.bin'
    node = NodeProcess('audio_node', domain_id, PARAMS + ['-p', f'model_path:={missing}'])
    node.process.wait(30)
    assert node.process.returncode == 1
    assert str(missing) in node.output() and 'setup.sh' in node.output()
