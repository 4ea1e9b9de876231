"""speech_node as an installed process over Fast DDS: espeak-ng lines in, Transcripts out."""
import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from ros_harness import CONFIG, NodeProcess, RosProbe
from std_msgs.msg import Bool

from avar_msgs.msg import ActivitySet, AudioChunk, Transcript
from avar_ros.core.speech.audio import NS, sample_time_ns
from avar_ros.core.speech.endpoint import Endpointer
from avar_ros.core.speech.audio import to_mono
from avar_ros.core.speech.replay import synthesise_track
from avar_ros.ros import qos, topics

pytestmark = pytest.mark.ros
PARAMS = ['--params-file', str(CONFIG / 'speech_recognizer.yaml')]
T0 = 1_000 * NS + 123_456


class Line:
    """An utterance for synthesise_track."""

    def __init__(self, start, text):
        self.start, self.text = start, text


def chunks(track, rate, t0, seconds=0.1, channels=1):
    """Cut `track` (interleaved int16) into AudioChunks stamped on the sample clock from `t0`."""
    n = int(seconds * rate)
    out = []
    for begin in range(0, len(track) // channels, n):
        msg = AudioChunk(sample_rate=rate, channels=channels,
                         samples=track[begin * channels:(begin + n) * channels].tolist())
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(
            sample_time_ns(t0, begin, rate), NS)
        msg.header.frame_id = 'microphone'
        out.append(msg)
    return out


def expected_stamps(messages):
    """(start ns, end ns) of each utterance, as the core endpointer computes them."""
    endpointer, out = Endpointer(), []
    for m in messages:
        stamp = m.header.stamp.sec * NS + m.header.stamp.nanosec
        out += [s for s in endpointer.push(to_mono(np.asarray(m.samples, np.int16), m.channels),
                                           stamp, m.sample_rate) if s.final]
    return [(s.start_ns, s.end_ns) for s in out + endpointer.flush()]


def ns(t):
    return t.sec * NS + t.nanosec


def bad_chunks():
    """One chunk of each kind the node must refuse: rate, channels, interleave, empty, huge."""
    def chunk(rate, channels, samples, sec=2000):
        msg = AudioChunk(sample_rate=rate, channels=channels, samples=samples)
        msg.header.stamp.sec = sec
        return msg
    return [chunk(1000, 1, [1] * 100), chunk(16000, 0, [1] * 100), chunk(16000, 2, [1] * 101),
            chunk(16000, 1, []), chunk(48000, 1, [0] * (48000 * 11))]


def connect(probe, node):
    out = probe.collect(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
    diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
    pub = probe.node.create_publisher(AudioChunk, topics.AUDIO, qos.RESULTS)
    assert probe.wait_for_subscribers(pub, timeout=60.0), node.output()
    return out, diagnostics, pub


def test_lines_at_16k_and_44k_give_one_transcript_each_with_exact_stamps(domain_id):
    a, spans_a = synthesise_track([Line(0.5, 'I am going to sweep the floor')], 3.0, 16000,
                                  snr_db=20)
    b, spans_b = synthesise_track([Line(0.5, 'let me peel the potatoes')], 3.0, 44100,
                                  snr_db=20)
    t1 = T0 + 3 * NS
    messages = chunks(a, 16000, T0) + chunks(b, 44100, t1)
    with NodeProcess('speech_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, _, pub = connect(probe, node)
        probe.publish_paced(pub, messages, 0.02)
        assert probe.spin_until(lambda: len(out) >= 2, 60.0), node.output()
        probe.spin_for(1.0)
    assert len(out) == 2, [m.text for m in out]
    assert 'sweep' in out[0].text.lower() and 'peel' in out[1].text.lower()
    assert [(ns(m.start), ns(m.header.stamp)) for m in out] == expected_stamps(messages)
    for m, (start, end), t0 in zip(out, spans_a + spans_b, (T0, t1)):
        assert abs((ns(m.start) - t0) / NS - start) < 0.08
        assert abs((ns(m.header.stamp) - t0) / NS - end) < 0.1
        assert 0.0 < m.confidence <= 1.0 and m.header.frame_id == 'microphone'


def test_bad_chunks_are_counted_and_good_speech_still_heard(domain_id):
    track, _ = synthesise_track([Line(0.5, 'please chop the carrots')], 3.0, 16000, snr_db=20)
    good = chunks(track, 16000, T0)
    back = chunks(track[:1600], 16000, T0)  # starts before the end of what came before
    messages = good[:10] + bad_chunks() + back + good[10:]
    with NodeProcess('speech_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        probe.publish_paced(pub, messages, 0.02)
        assert probe.spin_until(lambda: len(out) >= 1, 60.0), node.output()

        def counted():
            status = [s for d in diagnostics for s in d.status if s.name == 'speech_recognizer']
            return status and {kv.key: kv.value for kv in status[-1].values}
        assert probe.spin_until(lambda: counted() and counted().get('transcripts') == '1', 10.0)
        assert node.alive()
    values = counted()
    assert [values[f'rejected_{r}'] for r in ('rate', 'channels', 'interleave', 'empty', 'huge',
                                              'stamp_back')] == ['1'] * 6
    assert values['chunks'] == str(len(good))
    assert len(out) == 1 and 'chop' in out[0].text.lower()
    assert 'audio chunk refused (rate)' in node.output()


def test_nothing_is_heard_while_the_robot_speaks(domain_id):
    track, _ = synthesise_track([Line(0.5, 'stir the soup'), Line(3.5, 'wipe the table')], 6.0,
                                16000, snr_db=20)
    messages = chunks(track, 16000, T0)
    with NodeProcess('speech_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, _, pub = connect(probe, node)
        speaking = probe.node.create_publisher(Bool, topics.ROBOT_SPEAKING, qos.RESULTS)
        assert probe.wait_for_subscribers(speaking, timeout=10.0)
        speaking.publish(Bool(data=True))
        probe.spin_for(0.5)
        probe.publish_paced(pub, messages[:30], 0.02)
        speaking.publish(Bool(data=False))
        probe.spin_for(0.5)
        probe.publish_paced(pub, messages[30:], 0.02)
        assert probe.spin_until(lambda: len(out) >= 1, 60.0), node.output()
        probe.spin_for(1.5)
    assert len(out) == 1 and 'wipe' in out[0].text.lower()


def test_an_enrolled_verb_is_heard_by_rescoring_and_counted(domain_id):
    """Whisper alone writes 'need'; the class set from /avar/activities makes it 'knead'."""
    track, _ = synthesise_track([Line(0.5, 'I knead the dough')], 3.0, 16000, snr_db=40)
    with NodeProcess('speech_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, pub = connect(probe, node)
        classes = probe.node.create_publisher(ActivitySet, topics.ACTIVITIES, qos.LATCHED)
        classes.publish(ActivitySet(labels=['sweep', 'knead'], verbs=['sweep', 'knead'],
                                    synonyms=['brush', '']))
        assert probe.spin_until(lambda: "'Kitchen work: sweep, brush, knead.'" in node.output(),
                                30.0), node.output()
        probe.publish_paced(pub, chunks(track, 16000, T0), 0.02)
        assert probe.spin_until(lambda: len(out) >= 1, 60.0), node.output()

        def rescored():
            status = [s for d in diagnostics for s in d.status if s.name == 'speech_recognizer']
            return status and {kv.key: kv.value for kv in status[-1].values}.get('rescored')
        assert probe.spin_until(lambda: rescored() == '1', 10.0), node.output()
    assert len(out) == 1 and 'knead' in out[0].text.lower(), out[0].text


def test_sensor_sim_speaks_the_session_to_speech_node(domain_id, tmp_path):
    from avar_ros.core.data.synthetic import generate_session
    session = generate_session(2, segments=1, segment_duration=(3.0, 3.0), transition=(0.5, 0.5),
                               speech_rate=1.0, neutral_rate=0.0, contradiction_rate=0.0)
    session.save(tmp_path / 'session.npz')
    (line,) = session.utterances
    sim_params = ['--params-file', str(CONFIG / 'sensor_sim.yaml'), '-p',
                  f'recording:={tmp_path / "session.npz"}', '-p', 'audio:=espeak', '-p',
                  'start_delay:=3.0']
    with NodeProcess('speech_node', domain_id, PARAMS) as speech, RosProbe(domain_id) as probe:
        out = probe.collect(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
        audio = probe.collect(AudioChunk, topics.AUDIO, qos.RESULTS)
        probe.wait_for_publishers(topics.SPEECH_TRANSCRIPT, timeout=60.0)
        with NodeProcess('sensor_sim_node', domain_id, sim_params) as sim:
            assert probe.spin_until(lambda: not sim.alive(), 30.0), sim.output()
            assert sim.process.returncode == 0, sim.output()
        assert probe.spin_until(lambda: len(out) >= 1, 30.0), speech.output()
        probe.spin_for(1.0)
    stamps = [ns(m.header.stamp) for m in audio]
    assert [s - stamps[0] for s in stamps] == [k * 800 * NS // 16000 for k in range(len(audio))]
    assert all(m.sample_rate == 16000 and len(m.samples) <= 800 for m in audio)
    assert len(out) == 1 and 'wipe' in out[0].text.lower(), [m.text for m in out]
    spoken_from = stamps[0] + int((line.start - session.stamps[0]) * NS)
    assert 0 <= ns(out[0].start) - spoken_from < 0.3 * NS


def test_pipeline_with_speech_audio_hears_and_classifies_the_lines(
        domain_id, monkeypatch, tmp_path):
    """`avar demo --speech audio`: sensor_sim audio -> speech_node -> audio_node -> fusion."""
    from avar_ros.cli.pipeline import run_pipeline
    from avar_ros.core.data.synthetic import generate_session
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
    session = generate_session(11, duration=24.0)
    session.save(tmp_path / 'session.npz')
    run = run_pipeline(str(tmp_path / 'session.npz'), rate=1.0, speech='audio')
    assert len(run.heard) == len(session.utterances) == 2, run.heard
    assert 'roll' in run.heard[1].lower()
    assert run.audio >= 1 and len(run.activities) >= 8
    assert any(m.used_audio and m.audio.label == 'roll' for _, m in run.activities)


def test_every_run_time_decoder_setting_is_a_settable_parameter_of_the_recogniser():
    import inspect
    from avar_ros.core.speech.recogniser import WhisperRecogniser
    from avar_ros.nodes.speech_node import DECODER, PARAMETERS
    settable = {p.name for p in PARAMETERS if not p.read_only}
    arguments = inspect.signature(WhisperRecogniser).parameters
    assert set(DECODER) <= settable and set(DECODER) <= set(arguments), \
        set(DECODER) - (settable & set(arguments))
    recogniser = WhisperRecogniser(beam_size=1)
    assert all(hasattr(recogniser, name) for name in DECODER)
