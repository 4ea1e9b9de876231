"""fusion: fuses each vision result with the speech heard around its window into /avar/activity."""
import time

import numpy as np

from avar_msgs.msg import Activity, ActivityProbabilities, ActivitySet
from avar_ros.core.activities import load_activities, UNKNOWN
from avar_ros.core.fusion.matching import AudioBuffer, GraceQueue
from avar_ros.core.fusion.model import FusionModel, probability_problem
from avar_ros.core.fusion.open_set import follow_classes, open_set_answer
from avar_ros.core.share import share_path
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.core.time_jumps import classify_step, JUMPED_BACK, OUT_OF_ORDER
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import stamp_to_ns
from avar_ros.ros.diagnostics import ERROR, NodeDiagnostics, OK, ReasonLogger, WARN
from avar_ros.ros.guard import GuardedNode
from avar_ros.ros.params import at_least, greater_than, in_range, NodeParameters, Param
from avar_ros.ros.spin import run_node

NODE_NAME = 'fusion'
MAX_REPORTED_MISMATCHES = 16  # distinct wrong class lists logged; later ones are only counted
PARAMETERS = (
    Param('model_path', '', 'fusion model file (.npz); empty = the installed '
          'share/avar_ros/models/fusion_default.npz', read_only=True),
    Param('audio_memory', 5.0, 'seconds before a window starts in which an utterance must have '
          'ended to be fused with it (utterances ending inside the window always count)',
          at_least(0.0)),
    Param('reject_threshold', 0.0, "fused confidence below which the answer is 'unknown' "
          '(0 = never reject)', in_range(0.0, 1.0)),
    Param('audio_buffer_size', 32, 'audio results kept for matching; the oldest go first',
          at_least(1), read_only=True),
    Param('max_gap', 1.0, 'a vision or audio stamp more than this many seconds before the newest '
          'one empties the audio buffer (the streams started over, e.g. a looped replay)',
          greater_than(0.0)),
    Param('audio_grace', 0.0, 'seconds a vision result may wait for an utterance that ended '
          'inside its window but has not arrived yet (0 = answer at once); adds up to this '
          'much latency while nobody speaks', at_least(0.0), read_only=True),
)
GRACE_CHECK_S = 0.01  # period of the check for vision results whose grace period is over


class FusionNode(GuardedNode):
    """Subscribes the vision and audio probabilities, publishes the fused Activity."""

    def __init__(self, **kwargs):
        """Declare parameters, load the fusion model, create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS)
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.warnings = ReasonLogger(self.get_logger())
        self.reported_mismatches = set()
        self.model, self.model_problem = self.load_model()
        self.audio = AudioBuffer(self.params['audio_buffer_size'])
        self.newest = {'vision': None, 'audio': None}  # newest stamp per input, int ns
        self.audio_restarted = False  # an audio jump since the last vision result
        self.waiting = GraceQueue(self.params['audio_grace'])
        if self.waiting.grace > 0:
            self.create_timer(GRACE_CHECK_S, self.grace_timer_callback)
        self.publisher = self.create_publisher(Activity, topics.ACTIVITY, qos.RESULTS)
        self.create_subscription(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                 self.vision_callback, qos.RESULTS)
        self.create_subscription(ActivityProbabilities, topics.AUDIO_PROBABILITIES,
                                 self.audio_callback, qos.RESULTS)
        self.create_subscription(ActivitySet, topics.ACTIVITIES, self.activities_callback,
                                 qos.LATCHED)

    def load_model(self):
        """Return (model, problem): the model file, or unit weights and why it could not load."""
        path = self.params['model_path'] or share_path('models', 'fusion_default.npz')
        try:
            model = FusionModel.load(path)
            self.get_logger().info(f'fusion model {path} over {list(model.labels)}')
            return model, ''
        except (FileNotFoundError, ValueError) as err:
            labels = [c.label for c in load_activities(share_path('config', 'activities.yaml'))]
            self.get_logger().error(f'{err}: falling back to UNTRAINED unit weights, '
                                    f'p_f = softmax(p_a + p_v), over {labels}')
            return FusionModel.unit(labels), f'fallback unit weights ({err})'

    def accepted(self, msg: ActivityProbabilities, source: str) -> bool:
        """Count `msg`; return whether it is a valid distribution over the model's classes."""
        problem = probability_problem(msg.labels, msg.probabilities)
        if problem:
            self.diagnostics.counters[f'{source}_invalid'] += 1
            self.warnings.warning(f'{source}_invalid', f'dropped a {source} result: {problem}')
            return False
        if tuple(msg.labels) != self.model.labels:
            self.diagnostics.counters[f'{source}_class_mismatch'] += 1
            key = (source, tuple(msg.labels))
            if (key not in self.reported_mismatches
                    and len(self.reported_mismatches) < MAX_REPORTED_MISMATCHES):
                self.reported_mismatches.add(key)
                self.get_logger().error(
                    f'{source} classes {list(msg.labels)} differ from the fusion model\'s '
                    f'{list(self.model.labels)}: such {source} results are dropped'
                    + (' (answers come from vision alone)' if source == 'audio' else ''))
            return False
        return True

    def check_time(self, source: str, stamp: int) -> None:
        """Drop the previous pass's audio when a stream jumps back by more than max_gap.

        An audio jump: every buffered result is older than the restart. A vision jump: the
        buffer holds the new pass's audio only if audio jumped since the last vision result.
        """
        step = classify_step(stamp, self.newest[source], seconds_to_ns(self.params['max_gap']))
        if step == JUMPED_BACK:
            self.diagnostics.counters[step] += 1
            if source == 'audio' or not self.audio_restarted:
                self.audio = AudioBuffer(self.params['audio_buffer_size'])
        if step != OUT_OF_ORDER:
            self.newest[source] = stamp
        if source == 'audio':
            self.audio_restarted |= step == JUMPED_BACK
        else:
            self.audio_restarted = False

    def activities_callback(self, msg: ActivitySet) -> None:
        """Follow the pipeline's class set: a new class starts with fusion weights 1."""
        if tuple(msg.labels) == self.model.labels:
            return
        self.model = follow_classes(self.model, msg.labels)
        self.reported_mismatches.clear()
        self.diagnostics.counters['class_set_updates'] += 1
        self.get_logger().info(f'classes now {list(self.model.labels)} (new ones with unit '
                               'weights until the fusion is retrained)')

    def audio_callback(self, msg: ActivityProbabilities) -> None:
        """Buffer a speech result; rejected ones ('unknown') name no activity: p_a stays 0."""
        self.diagnostics.counters['audio_in'] += 1
        stamp = stamp_to_ns(msg.header.stamp)
        self.check_time('audio', stamp)
        if msg.label == UNKNOWN:
            self.diagnostics.counters['audio_rejected'] += 1
        elif self.accepted(msg, 'audio'):
            self.audio.add(stamp, msg)
        else:
            return
        self.waiting.heard(stamp)
        self.release_waiting()

    def vision_callback(self, msg: ActivityProbabilities) -> None:
        """Hold a valid vision result for late audio (`audio_grace`), then fuse it."""
        self.diagnostics.counters['vision_in'] += 1
        stamp = stamp_to_ns(msg.header.stamp)
        self.check_time('vision', stamp)
        if self.accepted(msg, 'vision'):
            self.waiting.push(stamp, msg, time.monotonic())
            self.release_waiting()

    def grace_timer_callback(self) -> None:
        """Fuse the vision results whose grace period is over."""
        self.release_waiting()

    def release_waiting(self) -> None:
        """Fuse and publish every vision result that need wait no longer, oldest first."""
        for msg in self.waiting.ready(time.monotonic()):
            self.fuse(msg)

    def fuse(self, msg: ActivityProbabilities) -> None:
        """Fuse a vision result with the latest matching utterance; publish with its stamp."""
        with self.diagnostics.timer:
            stamp = stamp_to_ns(msg.header.stamp)
            start = stamp_to_ns(msg.window_start)
            memory = seconds_to_ns(self.params['audio_memory'])
            audio = self.audio.latest(start, stamp, memory)
            self.audio.drop_before(start - memory)
            p_audio = None if audio is None else np.asarray(audio.probabilities)
            fused = open_set_answer(self.model.predict(np.asarray(msg.probabilities), p_audio,
                                                       self.params['reject_threshold']),
                                    msg.label, audio is not None)
            out = Activity(header=msg.header, label=fused.label, confidence=fused.confidence,
                           labels=list(fused.labels), used_audio=audio is not None, vision=msg,
                           audio=audio or ActivityProbabilities())
            out.probabilities = fused.probabilities.tolist()
            self.publisher.publish(out)
        self.diagnostics.counters['activity_out'] += 1
        self.diagnostics.counters['fused_with_audio'] += audio is not None

    def health(self):
        """Level, message and key-values for /diagnostics."""
        counters = self.diagnostics.counters
        if counters['vision_class_mismatch']:
            level = ERROR
        elif self.model_problem or any(
                counters[k] for k in ('audio_class_mismatch', 'vision_invalid', 'audio_invalid')):
            level = WARN
        else:
            level = OK
        message = (f'{counters["activity_out"]} activities, {counters["fused_with_audio"]} '
                   f'with speech; model: {self.model_problem or "trained"}')
        return level, message, {'model': self.model_problem or 'trained',
                                'audio_buffered': str(len(self.audio)),
                                'vision_waiting': str(len(self.waiting))}


def main(args=None):
    """Run the fusion node until Ctrl-C or shutdown."""
    run_node(FusionNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
