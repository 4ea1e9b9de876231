"""sensor_sim: replays a recording onto the input topics, with its ground truth for scoring.

It stands in for the Kinect + OpenPose (skeleton frames) and the microphone + speech recogniser
(transcripts). It schedules by the clock it stamps with: the node clock (system time, or sim time
under use_sim_time), or, with `publish_clock`, its own steady replay clock that it publishes on
/clock for nodes running with use_sim_time:=true (as `ros2 bag play --clock` does); then every
pass of a looped replay carries the same stamps and /clock jumps back at each loop.
With `audio` set it stands in for the microphone alone (AudioChunks on /audio, for speech_node).
"""
import time
from pathlib import Path

from rclpy.clock import Clock, ClockType
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg

from avar_msgs.msg import AudioChunk, GroundTruth, SkeletonArray, Transcript
from avar_ros.core.data.readers import load_recording
from avar_ros.core.data.replay import FRAME, ReplaySchedule
from avar_ros.core.data.sequence import Utterance
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.share import share_path
from avar_ros.core.speech.audio import read_wav
from avar_ros.core.speech.replay import AudioChunker, synthesise_track
from avar_ros.core.speech.synthesis import Voice
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.ros import qos, topics
from avar_ros.ros.clock import watch_clock_jumps
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp
from avar_ros.ros.diagnostics import NodeDiagnostics, OK
from avar_ros.ros.guard import GuardedNode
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
    Param('wait_for_subscribers', 0, 'the replay (and its start_delay) begins only once the '
          'skeleton and transcript topics each have this many matched subscriptions, so a '
          'slow discovery loses no frame; 0 = do not wait', at_least(0), True),
    Param('seed', 0, 'seed of the generated synthetic session (recording empty)', at_least(0),
          True),
    Param('duration', 60.0, 'seconds of the generated synthetic session (recording empty)',
          greater_than(0.0), True),
    Param('publish_clock', False, 'publish /clock from a steady replay clock (run the other nodes '
          'with use_sim_time:=true); a looped replay then repeats its stamps and /clock jumps '
          'back at every loop, as `ros2 bag play --clock --loop` does', None, True),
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


class SensorSimNode(GuardedNode):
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
        self.clock = (self.create_publisher(ClockMsg, topics.CLOCK, 10)
                      if p['publish_clock'] else None)
        self.start = None  # replay-clock int ns of the first event, set on the first tick
        self.start_stamp = None  # its stamp (int ns)
        self.microphone = self.create_publisher(AudioChunk, topics.AUDIO, qos.RESULTS) \
            if self.audio else None
        self.next_report = 0.0
        self.finished_at = None
        self.get_logger().info(
            f'replaying {self.sequence.source or p["recording"]}: {len(self.sequence)} frames, '
            f'{len(self.sequence.utterances)} utterances, {self.sequence.duration:.1f} s '
            f'at rate {p["rate"]:g}')
        period = self.schedule.pass_length / max(len(self.sequence), 1) / 4
        self.create_timer(min(max(period, 0.001), 0.01), self.timer_callback,
                          clock=Clock(clock_type=ClockType.STEADY_TIME) if self.clock else None)
        # A jump of the node clock (sim time restarted or skipped) moves the replay start with
        # it, so the schedule neither stalls nor floods.
        self.jump_handle = watch_clock_jumps(self, self.clock_jumped)

    def now(self) -> int:
        """Int ns on the replay clock: steady with publish_clock, else the node clock."""
        if self.clock:
            return time.monotonic_ns()
        return self.get_clock().now().nanoseconds

    def clock_jumped(self, jump) -> None:
        """Shift the replay start by the jump of the node clock."""
        self.diagnostics.counters['clock_jumps'] += 1
        if self.start is not None and not self.clock:
            self.start += jump.delta.nanoseconds
            self.start_stamp = self.start

    def subscribers_ready(self) -> bool:
        """Whether the inputs have `wait_for_subscribers` matched subscriptions each."""
        needed = self.params['wait_for_subscribers']
        return all(publisher.get_subscription_count() >= needed
                   for publisher in (self.skeletons, self.transcripts))

    def timer_callback(self) -> None:
        """Publish every event due by now (due times count from the start, no drift)."""
        if self.start is None:
            if not self.clock and self.get_clock().now().nanoseconds == 0:
                return  # use_sim_time and no /clock yet
            if not self.subscribers_ready():
                return
            delay = seconds_to_ns(self.params['start_delay'])
            self.start = self.now() + delay
            self.start_stamp = time.time_ns() + delay if self.clock else self.start
        elapsed_ns = self.now() - self.start
        elapsed = elapsed_ns * 1e-9  # relative: float seconds are exact enough to schedule
        # with publish_clock every pass repeats the stamps of the first
        length = self.schedule.pass_length if self.clock else 0.0
        if self.clock:
            length_ns = seconds_to_ns(length)
            passes = max(elapsed_ns, 0) // length_ns if self.params['loop'] else 0
            self.clock.publish(ClockMsg(clock=ns_to_stamp(
                self.start_stamp + max(elapsed_ns, 0) - passes * length_ns)))
        for event in self.schedule.due(elapsed):
            # (t + k L) - k L is t only to ~1e-16 k L s: rounded to the ns, passes repeat bit
            # for bit
            shift = event.loop * length
            end = self.start_stamp + seconds_to_ns(event.time - shift)
            if event.kind == FRAME:
                self.publish_frame(event.index, end)
            elif self.audio is None:
                start = self.start_stamp + seconds_to_ns(event.start - shift)
                self.publish_utterance(event.index, start, end)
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
        return (OK, f'{c["frames_published"]}/{self.schedule.frames} frames, '
                f'loop {self.schedule.loops_done}', {})


def main(args=None):
    """Run sensor_sim until the recording ends (unless looping), Ctrl-C or shutdown."""
    run_node(SensorSimNode, NODE_NAME, args, until=lambda node: node.done)


if __name__ == '__main__':
    main()
