"""speech_recognizer: microphone audio (/audio or a sound card) -> one Transcript per utterance."""
from collections import deque

import numpy as np
from std_msgs.msg import Bool

from avar_msgs.msg import ActivitySet, AudioChunk, Transcript
from avar_ros.core.activities import load_activities
from avar_ros.core.speech.audio import SampleClock
from avar_ros.core.speech.endpoint import EndpointConfig
from avar_ros.core.speech.recogniser import (
    build_prompt, HYPOTHESES, MODEL_SHA256, NBEST_MARGIN, RESCORE_MARGIN,
    REWRITE_MIN_CONFIDENCE, SECOND_LOOK_SPEED, SLOT_CANDIDATES, WhisperRecogniser)
from avar_ros.core.speech.rescoring import activity_forms
from avar_ros.core.speech.transcriber import StreamingTranscriber
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import ns_to_stamp, stamp_to_ns
from avar_ros.ros.diagnostics import OK, ReasonLogger, WARN, NodeDiagnostics
from avar_ros.ros.guard import GuardedNode
from avar_ros.ros.params import NodeParameters, Param, at_least, greater_than, in_range
from avar_ros.ros.spin import run_node

NODE_NAME = 'speech_recognizer'
SLOW_S = 0.6  # median decode time per utterance above which diagnostics warn, s
ENDPOINT = ('start_db', 'stop_db', 'min_level_db', 'end_silence', 'speculate_silence', 'pre_roll',
            'min_speech', 'max_utterance')
DECODER = ('beam_size', 'context_pad', 'denoise', 'rescore_margin', 'hypotheses', 'nbest_margin',
           'slot_candidates', 'rewrite_min_confidence', 'second_look_speed')  # run-time settable
PARAMETERS = (
    Param('device', '', "sound card (sounddevice name or index); '' = subscribe to /audio",
          read_only=True),
    Param('device_rate', 16000, 'capture rate of the sound card, Hz', in_range(8000, 48000), True),
    Param('device_channels', 1, 'channels captured from the sound card', in_range(1, 8), True),
    Param('model_path', '', "Whisper CTranslate2 directory; '' = the bundled tiny.en",
          read_only=True),
    Param('model_sha256', '', "sha256 of model.bin; '' = the pinned one for the bundled model",
          read_only=True),
    Param('beam_size', 5, 'decoder beam width (1 = greedy)', at_least(1)),
    Param('threads', 2, 'CPU threads of the decoder', at_least(1), True),
    Param('prompt', '', "decoder prompt; '' = built from the class set", read_only=True),
    Param('context_pad', 1.0, 's of silence the encoder sees after an utterance; 0 = '
          "Whisper's full 30 s window (about 4 times the compute)", at_least(0.0)),
    Param('denoise', 1.0, 'over-subtraction factor of the spectral noise subtraction before '
          'decoding; 0 = off', at_least(0.0)),
    Param('rescore_margin', RESCORE_MARGIN, 'a transcript naming no activity is replaced by a '
          'rewrite with a verb form in place of a word that sounds alike when the rewrite is at '
          'most this much less likely, nats; 0 = off', at_least(0.0)),
    Param('hypotheses', HYPOTHESES, 'beam hypotheses looked at: when the best names no '
          'activity, the first that does is taken within nbest_margin (1 = the best only)',
          at_least(1)),
    Param('nbest_margin', NBEST_MARGIN, 'total log-probability such a hypothesis may lie below '
          'the best, nats', at_least(0.0)),
    Param('slot_candidates', SLOT_CANDIDATES, 'rescoring also tries, per verb slot ("I will _"), '
          'this many activity words the decoder finds likeliest there; 0 = none', at_least(0)),
    Param('rewrite_min_confidence', REWRITE_MIN_CONFIDENCE, 'a rewrite whose confidence (exp of '
          'its mean token log-probability) is lower is not taken', in_range(0.0, 1.0)),
    Param('second_look_speed', SECOND_LOOK_SPEED, 'rescoring also decodes the utterance played '
          'this fast (0.8 = 20 % slower and lower) and scores what it hears that names an '
          'activity with the rewrites; 0 = off', in_range(0.0, 2.0)),
    Param('activities_file', '', "activities YAML for the prompt; '' = the installed one",
          read_only=True),
    Param('start_db', 9.0, 'onset level above the noise floor, dB', greater_than(0.0), True),
    Param('stop_db', 5.0, 'speech continues above the noise floor by this, dB',
          greater_than(0.0), True),
    Param('min_level_db', -55.0, 'quieter frames are never speech, dB full scale',
          in_range(-120.0, 0.0), True),
    Param('end_silence', 0.3, 'a pause this long ends an utterance, s', greater_than(0.0), True),
    Param('speculate_silence', 0.1, 'a pause this long starts a speculative decode, s',
          greater_than(0.0), True),
    Param('pre_roll', 0.2, 'audio kept before an onset, s', at_least(0.0), True),
    Param('min_speech', 0.2, 'shorter utterances are dropped, s', greater_than(0.0), True),
    Param('max_utterance', 15.0, 'longer speech is cut, s', greater_than(0.0), True),
    Param('max_chunk_seconds', 10.0, 'longer chunks are refused, s', greater_than(0.0), True),
    Param('mute_while_robot_speaks', True, 'ignore audio while /robot/speaking is true'),
)


class SpeechNode(GuardedNode):
    """Endpoints the audio stream and publishes what the recogniser heard in each utterance."""

    def __init__(self, **kwargs):
        """Load the recogniser, start the transcriber, subscribe to audio (or open the card)."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS, self.parameters_changed)
        p = self.params.values
        self.diagnostics = NodeDiagnostics(self, self.status)
        self.reasons = ReasonLogger(self.get_logger())
        activities = load_activities(p['activities_file'] or None)
        pinned = None if p['model_path'] else MODEL_SHA256
        words = [(a.verb, a.synonyms) for a in activities]
        recogniser = WhisperRecogniser(
            p['model_path'] or None, p['model_sha256'] or pinned, threads=p['threads'],
            prompt=p['prompt'] or build_prompt(words), words=words,
            **{name: p[name] for name in DECODER})
        self.transcriber = StreamingTranscriber(
            recogniser, self.transcript_ready,
            EndpointConfig(**{k: p[k] for k in ENDPOINT}), p['max_chunk_seconds'])
        self.decode_times = deque(maxlen=200)
        self.muted = False
        self.frame_id = ''
        self.publisher = self.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT, qos.RESULTS)
        self.create_subscription(ActivitySet, topics.ACTIVITIES, self.activities_callback,
                                 qos.LATCHED)
        self.create_subscription(Bool, topics.ROBOT_SPEAKING, self.speaking_callback,
                                 qos.RESULTS)
        self.stream = self.open_device() if p['device'] else self.create_subscription(
            AudioChunk, topics.AUDIO, self.audio_callback, qos.RESULTS)
        self.get_logger().info(f'recogniser {recogniser.model_dir}, prompt {recogniser.prompt!r}')

    def parameters_changed(self, changed) -> None:
        """Apply run-time changes of the decoder settings."""
        recogniser = self.transcriber.recogniser
        for name in DECODER:
            setattr(recogniser, name, changed.get(name, getattr(recogniser, name)))

    def open_device(self):
        """Capture from the sound card named by `device` (sounddevice is imported only here)."""
        import sounddevice
        p = self.params.values
        device = int(p['device']) if p['device'].isdigit() else p['device']
        clock = SampleClock(p['device_rate'])

        def block(data, frames, _time, status):
            if status:
                self.reasons.warning('device', f'sound card: {status}')
            stamp = clock.stamp(self.get_clock().now().nanoseconds, frames)
            self.take(data.reshape(-1), p['device_channels'], p['device_rate'], stamp)

        stream = sounddevice.InputStream(
            device=device, samplerate=p['device_rate'], channels=p['device_channels'],
            dtype='int16', blocksize=p['device_rate'] // 20, callback=block)
        stream.start()
        return stream

    def audio_callback(self, msg: AudioChunk) -> None:
        """Feed one chunk; a bad one is counted and logged, the stream goes on."""
        self.frame_id = msg.header.frame_id
        self.take(np.asarray(msg.samples, dtype=np.int16), msg.channels, msg.sample_rate,
                  stamp_to_ns(msg.header.stamp))

    def take(self, samples, channels: int, rate: int, stamp_ns: int) -> None:
        """Feed samples to the transcriber unless muted."""
        if self.muted and self.params['mute_while_robot_speaks']:
            self.diagnostics.counters['muted_chunks'] += 1
            return
        problem = self.transcriber.push(samples, channels, rate, stamp_ns)
        if problem:
            self.reasons.warning(problem, f'audio chunk refused ({problem}): {len(samples)} '
                                          f'samples, {channels} channels, {rate} Hz')

    def speaking_callback(self, msg: Bool) -> None:
        """Stop listening while the robot speaks; drop what was being heard."""
        if msg.data and not self.muted:
            self.transcriber.cancel()
        self.muted = msg.data

    def activities_callback(self, msg: ActivitySet) -> None:
        """Rebuild the prompt and the rescoring forms from a new class set (enrolment)."""
        words = [(v, [s for s in syn.split(',') if s]) for v, syn in zip(msg.verbs, msg.synonyms)]
        recogniser = self.transcriber.recogniser
        recogniser.forms = activity_forms(words)
        if not self.params['prompt']:
            recogniser.prompt = build_prompt(words)
            self.get_logger().info(f'prompt {recogniser.prompt!r}')

    def transcript_ready(self, result) -> None:
        """Publish one utterance (called from the decoding thread)."""
        msg = Transcript(start=ns_to_stamp(result.start_ns), text=result.text,
                         confidence=float(result.confidence))
        msg.header.stamp = ns_to_stamp(result.end_ns)
        msg.header.frame_id = self.frame_id
        self.publisher.publish(msg)
        self.decode_times.append(result.decode_s)

    def status(self):
        """Diagnostics level, message and the transcriber's counters."""
        median = float(np.median(self.decode_times)) if self.decode_times else 0.0
        slow = median > SLOW_S
        values = {k: str(v) for k, v in sorted(self.transcriber.counters.items())}
        values['rescored'] = str(self.transcriber.recogniser.rescored)
        values['nbest_picked'] = str(self.transcriber.recogniser.nbest_picked)
        values['decode_ms_median'] = f'{median * 1e3:.1f}'
        values['muted'] = str(self.muted)
        return (WARN if slow else OK), ('slow: median decode above 0.6 s' if slow else 'ok'), \
            values

    def destroy_node(self):
        """Stop the sound card and the decoding thread."""
        if self.params['device']:
            self.stream.close()
        self.transcriber.close()
        super().destroy_node()


def main(args=None):
    """Run the speech node; exit 1 with a message when the model cannot be loaded."""
    run_node(SpeechNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
