"""audio_classifier: transcribed utterances -> activity probabilities (source "audio")."""
import os
import sys
import threading

from std_msgs.msg import String

from avar_msgs.msg import ActivityProbabilities, ActivitySet, Transcript
from avar_ros.core.activities import ActivityClass, UNKNOWN, load_activities
from avar_ros.core.audio.classifier import AudioClassifier
from avar_ros.core.audio.vectors import FastTextVectors
from avar_ros.core.audio.wordnet import WordNetCues
from avar_ros.core.fusion.model import DEFAULT_AUDIO_TEMPERATURE, read_audio_temperature
from avar_ros.core.share import share_path
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import probabilities_message, stamp_to_ns
from avar_ros.ros.clock import watch_clock_jumps
from avar_ros.ros.diagnostics import NodeDiagnostics, OK, WARN
from avar_ros.ros.guard import GuardedNode
from avar_ros.ros.params import NodeParameters, Param, at_least, in_range
from avar_ros.ros.spin import run_node

NODE_NAME = 'audio_classifier'
SLOW_MS = 50.0  # median processing time per utterance above which diagnostics warn, ms
SLOW_SAMPLES = 5  # utterances that median needs: one slow parse on a busy machine is no trend
PARAMETERS = (
    Param('model_path', '', 'fastText .bin model; empty = $AVAR_FASTTEXT_MODEL (built by setup)',
          read_only=True),
    Param('activities_file', '', 'activities YAML; empty = the installed config/activities.yaml',
          read_only=True),
    Param('fusion_model_path', '', 'fusion model file whose fitted audio temperature the softmax '
          'uses (the fusion node\'s model_path); empty = the installed '
          'share/avar_ros/models/fusion_default.npz', read_only=True),
    Param('min_similarity', 0.5, 'answer "unknown" when the best cosine similarity is below this',
          in_range(-1.0, 1.0)),
    Param('max_chars', 2000, 'longer transcripts are cut to this many characters', at_least(1)),
    Param('light_verb_resolution', True, 'resolve "going to / want to / let me X" down to X'),
    Param('wordnet_cues', True, 'score verbs no class lists, and tool / object nouns, by '
          'WordNet (cached tables, built on first use)', read_only=True),
    Param('text_topic_enabled', False, 'also classify std_msgs/String on /speech/text '
          '(stamped with the receive time)', read_only=True),
)


class AudioNode(GuardedNode):
    """Classifies each utterance by its content verb and publishes the probabilities."""

    def __init__(self, **kwargs):
        """Load the model and the class list, create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS, self.parameters_changed)
        self.cues_state = 'off'
        self.diagnostics = NodeDiagnostics(self, self.status)
        model = self.params['model_path'] or os.environ.get('AVAR_FASTTEXT_MODEL', '')
        if not model:
            raise FileNotFoundError('no model_path and $AVAR_FASTTEXT_MODEL is unset')
        temperature, self.temperature_problem = self.load_temperature()
        activities = load_activities(self.params['activities_file'] or None)
        self.classifier = AudioClassifier(
            FastTextVectors(model), activities, temperature, self.params['min_similarity'],
            self.params['max_chars'], self.params['light_verb_resolution'])
        self.start_cues(activities)
        # The first parse loads spaCy's lazy tables and pages in vectors (~0.3 s): do it now, not
        # on the first utterance.
        self.classifier.classify('I will stir the soup now')
        self.publisher = self.create_publisher(
            ActivityProbabilities, topics.AUDIO_PROBABILITIES, qos.RESULTS)
        self.create_subscription(Transcript, topics.SPEECH_TRANSCRIPT, self.transcript_callback,
                                 qos.RESULTS)
        if self.params['text_topic_enabled']:
            self.create_subscription(String, topics.SPEECH_TEXT, self.text_callback, qos.RESULTS)
        self.create_subscription(ActivitySet, topics.ACTIVITIES, self.activities_callback,
                                 qos.LATCHED)
        self.jump_handle = watch_clock_jumps(self, self.clock_jumped)
        self.get_logger().info(f'classifying {self.classifier.labels} with {model}')

    def load_temperature(self):
        """Return (T, problem): the fusion model's audio temperature, or the default and why."""
        path = self.params['fusion_model_path'] or share_path('models', 'fusion_default.npz')
        try:
            return read_audio_temperature(path), ''
        except (FileNotFoundError, ValueError) as err:
            self.get_logger().error(f'{err}: using the default audio temperature '
                                    f'{DEFAULT_AUDIO_TEMPERATURE}')
            return DEFAULT_AUDIO_TEMPERATURE, f'default temperature ({err})'

    def start_cues(self, activities) -> None:
        """Use the cached WordNet cues of `activities`, or build them in a worker thread.

        Building takes tens of seconds (a child process); until then verbs no class lists stay
        unknown, and the topics are served meanwhile.
        """
        if not self.params['wordnet_cues']:
            self.cues_state = 'off'
            return
        cues = WordNetCues.cached(activities)
        if cues is not None:
            self.classifier.cues, self.cues_state = cues, 'ready'
            return
        self.cues_state = 'building'
        threading.Thread(target=self.build_cues, args=(activities,), daemon=True).start()

    def build_cues(self, activities) -> None:
        """Build the WordNet cues of `activities` (worker thread), hand them to the classifier."""
        try:
            cues = WordNetCues.load(activities)
        except (FileNotFoundError, RuntimeError) as err:
            self.get_logger().error(f'no WordNet cues, verbs no class lists stay unknown: {err}')
            self.cues_state = f'unavailable ({err})'
            return
        if cues.labels == self.classifier.labels:
            self.classifier.cues, self.cues_state = cues, 'ready'
            self.get_logger().info('WordNet cues ready')

    def parameters_changed(self, changed) -> None:
        """Apply run-time changes of the tunables."""
        c = self.classifier
        c.min_similarity = changed.get('min_similarity', c.min_similarity)
        c.max_chars = changed.get('max_chars', c.max_chars)
        c.extractor.resolve_light_verbs = changed.get(
            'light_verb_resolution', c.extractor.resolve_light_verbs)

    def activities_callback(self, msg: ActivitySet) -> None:
        """Follow the pipeline's class set (a class enrolled on vision_node): name its verb too.

        The message carries no tools or objects: those of the classes the activities file names
        are kept; an enrolled class has its verb and synonyms (and WordNet's cues of them).
        """
        if tuple(msg.labels) == self.classifier.labels:
            return
        if not (len(msg.labels) == len(msg.verbs) == len(msg.synonyms)):
            self.get_logger().error(f'class set dropped: {len(msg.labels)} labels, '
                                    f'{len(msg.verbs)} verbs, {len(msg.synonyms)} synonyms')
            return
        old = self.classifier
        listed = {a.label: a for a in load_activities(self.params['activities_file'] or None)}
        activities = [ActivityClass(label, verb or label,
                                    tuple(w.strip() for w in synonyms.split(',') if w.strip()),
                                    *((listed[label].tools, listed[label].objects)
                                      if label in listed else ()))
                      for label, verb, synonyms in zip(msg.labels, msg.verbs, msg.synonyms)]
        self.classifier = AudioClassifier(old.vectors, activities, old.temperature,
                                          old.min_similarity, old.max_chars,
                                          extractor=old.extractor)
        self.start_cues(activities)
        self.diagnostics.counters['class_set_updates'] += 1
        self.get_logger().info(f'classes now {list(self.classifier.labels)} (from '
                               f'{topics.ACTIVITIES})')

    def transcript_callback(self, msg: Transcript) -> None:
        """Classify one recognised utterance; stamp = its end, window_start = its start."""
        end = stamp_to_ns(msg.header.stamp)
        self.classify(msg.text, end, min(stamp_to_ns(msg.start), end), msg.confidence)

    def text_callback(self, msg: String) -> None:
        """Classify plain text; it carries no time, so its receive time stamps the output."""
        now = self.get_clock().now().nanoseconds
        self.classify(msg.data, now, now)

    def clock_jumped(self, jump) -> None:
        """Count a jump of the clock that stamps speech/text (fusion restarts on the stamps)."""
        self.diagnostics.counters['clock_jumps'] += 1
        self.get_logger().info(f'clock jumped by {jump.delta.nanoseconds / 1e9:+.3f} s: '
                               'speech/text results are stamped on the new time')

    def classify(self, text: str, end: int, start: int, confidence: float = 1.0) -> None:
        """Classify `text` heard with `confidence` from `start` to `end` (int ns); publish any."""
        counters = self.diagnostics.counters
        counters['utterances'] += 1
        with self.diagnostics.timer:  # a parser or model failure is caught by the guard
            result = self.classifier.classify(text, confidence)
        for note in result.notes:
            counters[note] += 1
            self.get_logger().warning(f'transcript {note} ({len(text)} characters, '
                                      f'confidence {confidence})',
                                      throttle_duration_sec=5.0)
        if result.prediction is None:
            counters[f'no_output_{result.reason}'] += 1
            self.get_logger().info(f'no evidence ({result.reason}): {text[:80]!r}',
                                   throttle_duration_sec=5.0)
            return
        counters['unknown' if result.prediction.label == UNKNOWN else 'published'] += 1
        counters['decided_by_tool_or_object'] += result.cue is not None
        self.publisher.publish(probabilities_message(result.prediction, end, start, 'audio'))

    def status(self):
        """Diagnostics level, message and the last answers."""
        median = self.diagnostics.timer.median_ms(SLOW_SAMPLES)
        slow = median is not None and median > SLOW_MS
        message = 'slow: median processing above 50 ms' if slow else 'ok'
        problem = self.temperature_problem or (
            f'WordNet cues {self.cues_state}' if self.cues_state.startswith('unavailable')
            else '')
        message = problem or message
        return (WARN if slow or problem else OK), message, {
            'model': str(self.classifier.vectors.path),
            'temperature': f'{self.classifier.temperature:.4g}',
            'wordnet_cues': self.cues_state}


def main(args=None):
    """Run the audio classifier node; exit 1 with a message when the model cannot be loaded."""
    # spaCy's thinc imports torch when it can (~190 MB); this node needs none of it.
    sys.modules.setdefault('torch', None)
    run_node(AudioNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
