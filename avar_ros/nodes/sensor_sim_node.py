"""sensor_sim: replays a recording onto the input topics, with its ground truth for scoring.

It stands in for the Kinect + OpenPose (skeleton frames) and the microphone + speech recogniser
(transcripts), or, with `audio` set, for the microphone alone (AudioChunks on /audio, for
speech_node).
"""
import time
from pathlib import Path

from rclpy.node import Node
from rclpy.task import Future

from avar_msgs.msg import AudioChunk, GroundTruth, SkeletonArray, Transcript
from avar_ros.core.data.readers import load_recording
from avar_ros.core.data.replay import FRAME, ReplaySchedule
from avar_ros.core.data.sequence import Utterance
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.share import share_path
from avar_ros.core.speech.audio import read_wav
from avar_ros.core.speech.replay import AudioChunker, synthesise_track
from avar_ros.core.speech.synthesis import Voice
from avar_ros.ros import qos, topics
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp
from avar_ros.ros.diagnostics import OK, WARN, NodeDiagnostics
from avar_ros.ros.params import NodeParameters, Param, at_least, greater_than
from avar_ros.ros.spin import run_node

NODE_NAME = 'sensor_sim'
LINGER = 0.5  # seconds to stay up after the last message, so reliable samples get delivered
PARAMETERS = (
    Param('recording', '', 'path of a .npz sequence, .mcap bag or OpenPose JSON directory '
          "(a bare name is also looked up in share/avar_ros/data); '' = generate a synthetic "
          'session from seed and duration', read_only=True),
    Param('fps', 30.0, 'frame rate of an OpenPose JSON directory', greater_than(0.0), True),
    Param('rate', 1.0, 'replay speed factor (2.0 = twice as fast)', greater_than(0.0), True),
    Param('loop', False, 'start again after the last message instead of exiting', None, True),
    Param('frame_id', 'camera', 'frame_id of the published skeleton frames', None, True),
    Param('start_delay', 1.0, 'seconds to wait before the first message (subscribers match)',
          at_least(0.0), True),
    Param('seed', 0, 'seed of the generated synthetic session (recording empty)', at_least(0),
          True),
    Param('duration', 60.0, 'seconds of the generated synthetic session (recording empty)',
          greater_than(0.0), True),
    Param('audio', '', "'' = publish the transcripts; 'espeak' = speak the recording's lines "
          'with espeak-ng onto /audio; a WAV path = replay that file onto /audio from the start',
          read_only=True),
    Param('audio_rate', 16000, 'sample rate of the spoken lines (audio: espeak), Hz',
          at_least(8000), True),
    Param('audio_chunk', 0.05, 'seconds of audio per AudioChunk', greater_than(0.0), True),
    Param('audio_voice', 'en-us', 'espeak-ng voice of the spoken lines', None, True),
    Param('audio_snr_db', 0.0, 'white noise this many dB below the speech; 0 = faint room '
          'noise only', at_least(0.0), True),
)


def find_recording(path: str) -> Path:
    """Return `path`, or the bundled recording of that name in share/avar_ros/data."""
    bundled = share_path('data', path)
    return Path(path) if Path(path).exists() or not bundled.exists() else bundled


class SensorSimNode(Node):
    """Publishes skeleton frames, transcripts and ground truth at their recorded times."""

    def __init__(self, **kwargs):
        """Load or generate the recording, create the publishers and the replay timer."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS)
        p = self.params.values
        self.sequence = (load_recording(find_recording(p['recording']), fps=p['fps'])
                         if p['recording']
                         else generate_session(p['seed'], duration=p['duration']))
        self.schedule = ReplaySchedule(self.sequence, p['rate'], p['loop'])
        self.audio = self.load_audio() if p['audio'] else None
        self.done = Future()
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.skeletons = self.create_publisher(SkeletonArray, topics.OPENPOSE_SKELETONS,
                                               qos.SENSOR)
        self.transcripts = self.create_publisher(Transcript, topics.SPEECH_TRANSCRIPT,
                                                 qos.RESULTS)
        self.truth = self.create_publisher(GroundTruth, topics.GROUND_TRUTH, qos.RESULTS)
        self.microphone = self.create_publisher(AudioChunk, topics.AUDIO, qos.RESULTS) \
            if self.audio else None
        self.start_mono = time.monotonic() + p['start_delay']
        self.start_stamp = self.get_clock().now().nanoseconds + seconds_to_ns(p['start_delay'])
        self.next_report = 0.0
        self.finished_at = None
        self.get_logger().info(
            f'replaying {self.sequence.source or p["recording"]}: {len(self.sequence)} frames, '
            f'{len(self.sequence.utterances)} utterances, {self.sequence.duration:.1f} s '
            f'at rate {p["rate"]:g}')
        period = self.schedule.pass_length / max(len(self.sequence), 1) / 4
        self.create_timer(min(max(period, 0.001), 0.01), self.timer_callback)

    def timer_callback(self) -> None:
        """Publish every event due by now (due times count from the start, no drift)."""
        elapsed = time.monotonic() - self.start_mono
        for event in self.schedule.due(elapsed):
            if event.kind == FRAME:
                self.publish_frame(event.index, self.start_stamp + seconds_to_ns(event.time))
            elif self.audio is None:
                self.publish_utterance(event.index,
                                       self.start_stamp + seconds_to_ns(event.start),
                                       self.start_stamp + seconds_to_ns(event.time))
        if self.audio is not None:
            self.publish_audio(elapsed)
        if elapsed >= self.next_report:
            self.next_report += 10.0
            self.get_logger().info(
                f'{self.diagnostics.counters["frames_published"]} frames, '
                f'{self.diagnostics.counters["transcripts_published"]} transcripts published')
        if self.schedule.finished and (self.audio is None or self.audio.finished) \
                and self.finished_at is None:
            self.finished_at = elapsed
            self.get_logger().info(f'end of recording after '
                                   f'{self.diagnostics.counters["frames_published"]} frames')
        if self.finished_at is not None and elapsed > self.finished_at + LINGER:
            self.done.set_result(True)

    def publish_frame(self, index: int, stamp: int) -> None:
        """Publish frame `index` (and its ground truth) stamped `stamp` (int ns)."""
        msg = SkeletonArray(model='BODY_25', is_3d=self.sequence.is_3d, skeletons=[
            array_to_skeleton(s, pid) for s, pid in zip(self.sequence.frames[index],
                                                        self.sequence.person_ids[index])])
        msg.header.stamp = ns_to_stamp(stamp)
        msg.header.frame_id = self.params['frame_id']
        self.skeletons.publish(msg)
        self.diagnostics.counters['frames_published'] += 1
        if self.sequence.labels is not None:
            self.truth.publish(GroundTruth(header=msg.header,
                                           label=str(self.sequence.labels[index])))

    def publish_utterance(self, index: int, start: int, end: int) -> None:
        """Publish utterance `index` stamped with its mapped end (int ns)."""
        u = self.sequence.utterances[index]
        msg = Transcript(start=ns_to_stamp(start), text=u.text, confidence=float(u.confidence))
        msg.header.stamp = ns_to_stamp(end)
        self.transcripts.publish(msg)
        self.diagnostics.counters['transcripts_published'] += 1

    def load_audio(self) -> AudioChunker:
        """Build the audio track: the lines spoken at their times, or a WAV file."""
        p = self.params.values
        if p['rate'] != 1.0 or p['loop']:
            raise ValueError('audio replay needs rate 1.0 and loop false')
        if p['audio'] != 'espeak':
            samples, rate, channels = read_wav(p['audio'])
            return AudioChunker(samples, rate, channels, p['audio_chunk'])
        t0 = float(self.sequence.stamps[0])
        lines = [Utterance(u.start - t0, u.end - t0, u.text) for u in self.sequence.utterances]
        track, _ = synthesise_track(lines, self.sequence.duration, p['audio_rate'],
                                    Voice(p['audio_voice']), p['seed'],
                                    p['audio_snr_db'] or float('inf'))
        return AudioChunker(track, p['audio_rate'], 1, p['audio_chunk'])

    def publish_audio(self, elapsed: float) -> None:
        """Publish the audio chunks captured by now, stamped with their first sample."""
        for offset, samples in self.audio.due(elapsed):
            msg = AudioChunk(sample_rate=self.audio.rate, channels=self.audio.channels,
                             samples=samples.tolist())
            msg.header.stamp = ns_to_stamp(self.start_stamp + offset)
            msg.header.frame_id = 'microphone'
            self.microphone.publish(msg)
            self.diagnostics.counters['audio_chunks_published'] += 1

    def health(self):
        """Level, message and extra values for /diagnostics."""
        c = self.diagnostics.counters
        return (WARN if self.params.invalid_count else OK,
                f'{c["frames_published"]}/{self.schedule.frames} frames, '
                f'loop {self.schedule.loops_done}',
                {'invalid_parameters': str(self.params.invalid_count)})


def main(args=None):
    """Run sensor_sim until the recording ends (unless looping), Ctrl-C or shutdown."""
    run_node(SensorSimNode, NODE_NAME, args, until=lambda node: node.done)


if __name__ == '__main__':
    main()
