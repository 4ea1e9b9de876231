"""vision_classifier: classifies windows of refined skeletons with the graph-network model.

Also serves /avar/enroll (a new class from a span of the buffered skeletons) and publishes the
class set, latched, on /avar/activities at start-up and after every enrolment. An enrolment runs
in a worker thread while the service callback (a coroutine) waits for it, so the single-threaded
executor keeps classifying skeletons meanwhile.
"""
import os
import threading
from pathlib import Path

import numpy as np
from ament_index_python.packages import get_package_share_directory
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.task import Future

from avar_msgs.msg import ActivityProbabilities, ActivitySet, SkeletonStamped
from avar_msgs.srv import Enroll
from avar_ros.core.activities import load_activities, UNKNOWN
from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.core.time_jumps import classify_step, JUMPED_BACK
from avar_ros.core.vision.classifier import BACKENDS
from avar_ros.core.vision.enrollment import (enrol_span, load_with_enrolled, OpenWorldClassifier,
                                             reject_rule, SkeletonBuffer)
from avar_ros.core.vision.window import SlidingWindows
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import probabilities_message, skeleton_to_array, stamp_to_ns
from avar_ros.ros.diagnostics import NodeDiagnostics, OK, ReasonLogger, WARN
from avar_ros.ros.guard import GuardedNode
from avar_ros.ros.params import at_least, greater_than, in_range, NodeParameters, one_of, Param
from avar_ros.ros.spin import run_node

NODE_NAME = 'vision_classifier'
PARAMETERS = (
    Param('model_path', '', 'vision model .npz with its .json beside it; empty = the installed '
          'share/avar_ros/models/vision_default.npz', read_only=True),
    Param('backend', 'numpy', "inference path: 'numpy' (no torch, lean) or 'torch'",
          one_of(BACKENDS), read_only=True),
    Param('window_duration', 0.0, 'seconds of skeletons per window; 0 = from the model file',
          at_least(0.0)),
    Param('hop', 0.0, 'seconds of stamp time between windows; 0 = from the model file',
          at_least(0.0)),
    Param('min_frames', 0, 'fewest frames a window needs (0 = what the model was trained with); '
          'fewer: skipped and counted', at_least(0)),
    Param('max_missing_fraction', 0.7, 'largest share of undetected joint entries in a window '
          '(legs behind a table alone are 0.4); more: skipped and counted', in_range(0.0, 1.0)),
    Param('reject_threshold', 0.0, "when to answer 'unknown': 0 = the model file's fitted "
          'open-set score and threshold; > 0 = the best probability is below this; -1 = never',
          in_range(-1.0, 1.0)),
    Param('enroll_buffer_duration', 30.0, 'seconds of refined skeletons kept for /avar/enroll',
          greater_than(0.0), read_only=True),
    Param('enrolled_model_path', '', 'where /avar/enroll saves the model with the new class, '
          'and what is loaded at start-up when it exists (and has the same network as '
          'model_path); empty = $ROS_HOME/avar_ros/vision_enrolled.npz (ROS_HOME: ~/.ros)',
          read_only=True),
    Param('max_gap', 1.0, 'a stamp more than this many seconds before the newest one restarts '
          'the windows (the stream started over, e.g. a looped replay); a smaller step back is '
          'dropped as out of order', greater_than(0.0)),
    Param('max_buffered_frames', 1000, 'most frames the ring buffer holds whatever their stamps '
          '(bounded memory under very dense stamps); the oldest go first', at_least(2)),
)


class VisionNode(GuardedNode):
    """Ring buffer of /avar/skeleton; every hop publishes the last window's probabilities."""

    def __init__(self, **kwargs):
        """Load the model (ValueError if it is missing or corrupt), create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS, on_change=self.parameters_changed)
        path = self.params['model_path'] or str(
            Path(get_package_share_directory('avar_ros')) / 'models' / 'vision_default.npz')
        self.classifier = self.load_classifier(path)
        self.model = self.classifier.model
        self.windows = self._windows()
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.warnings = ReasonLogger(self.get_logger())
        self.publisher = self.create_publisher(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                               qos.RESULTS)
        self.create_subscription(SkeletonStamped, topics.REFINED_SKELETON,
                                 self.skeleton_callback, qos.SENSOR)
        self.buffer = SkeletonBuffer(self.params['enroll_buffer_duration'])
        self.class_set_publisher = self.create_publisher(ActivitySet, topics.ACTIVITIES,
                                                         qos.LATCHED)
        self._enrolling = threading.Lock()  # one enrolment at a time, each on the newest classes
        self._enrolled_wake = self.create_guard_condition(lambda: None)
        # Its own group: while the coroutine waits, the default group (skeletons, the wake-up
        # guard) stays free to run.
        self.create_service(Enroll, topics.ENROLL, self.enroll_callback,
                            callback_group=MutuallyExclusiveCallbackGroup())
        self.publish_class_set()
        self.get_logger().info(
            f'{path}: {self.model.config["name"]}, classes {self.classifier.labels}, '
            f'{self.windows.window_duration} s windows every {self.windows.hop} s, '
            f'{self.params["backend"]} backend, unknown: '
            f'{reject_rule(self.params["reject_threshold"])}')

    def _windows(self) -> SlidingWindows:
        p = self.params
        return SlidingWindows(p['window_duration'] or self.model.window_duration,
                              p['hop'] or self.model.hop, self._min_frames(),
                              p['max_missing_fraction'], p['max_buffered_frames'])

    def _min_frames(self) -> int:
        """The min_frames parameter, or (0) what the model was trained with (8 if unrecorded)."""
        return (self.params['min_frames']
                or self.model.info.get('options', {}).get('min_frames') or 8)

    def skeleton_callback(self, msg: SkeletonStamped) -> None:
        """Buffer one skeleton; classify and publish when it completes a window."""
        counters = self.diagnostics.counters
        counters['frames_in'] += 1
        stamp, joints = stamp_to_ns(msg.header.stamp), skeleton_to_array(msg.skeleton)
        if joints.shape != (NUM_JOINTS, 4):
            return self._bad('wrong_joint_count', f'{len(joints)} keypoints, need {NUM_JOINTS}')
        if not np.all(np.isfinite(joints)):
            return self._bad('non_finite', 'NaN or infinite keypoint')
        if msg.is_3d != self.model.is_3d:
            return self._bad('wrong_dimension', f'is_3d={msg.is_3d}, model: {self.model.is_3d}')
        newest = self.windows.newest if len(self.windows) else None
        if classify_step(stamp, newest, seconds_to_ns(self.params['max_gap'])) == JUMPED_BACK:
            counters['time_jumped_back'] += 1  # the stream started over: so do the windows
            self.windows.reset()
            self.buffer.reset()
        try:
            window = self.windows.push(stamp, joints)
        except ValueError as err:
            return self._bad('stamp_not_increasing', str(err))
        self.buffer.push(stamp, joints)
        if window is None:
            return
        if window.skip_reason:
            counters[f'skipped_{window.skip_reason}'] += 1
            return
        with self.diagnostics.timer:
            prediction = self.classifier.predict(window.seconds, window.joints,
                                                 self.params['reject_threshold'])
        counters['windows_unknown'] += prediction.label == UNKNOWN
        self.publisher.publish(probabilities_message(prediction, window.end, window.start,
                                                     'vision', msg.header.frame_id))
        counters['windows_classified'] += 1

    def _bad(self, reason: str, detail: str) -> None:
        self.diagnostics.counters[f'bad_{reason}'] += 1
        self.warnings.warning(reason, f'skeleton dropped ({reason}): {detail}')

    def load_classifier(self, path: str) -> OpenWorldClassifier:
        """Load `path`, or the enrolled model file when it exists and has the same network."""
        classifier, note = load_with_enrolled(path, self.enrolled_path(), self.params['backend'])
        if classifier.model.arch != 'gn':
            raise ValueError(f'vision model {path}: an ST-GCN model (arch stgcn) is for offline '
                             'comparison (avar evaluate vision); vision_node runs graph-network '
                             'models (arch gn) only')
        if note:
            self.get_logger().warning(note)
        return classifier

    def enrolled_path(self) -> Path:
        """The file /avar/enroll writes and start-up reads."""
        home = os.environ.get('ROS_HOME') or str(Path.home() / '.ros')
        return Path(self.params['enrolled_model_path']
                    or Path(home) / 'avar_ros' / 'vision_enrolled.npz')

    async def enroll_callback(self, request, response):
        """Add a class from the buffered span; refuse with the reason and change nothing.

        The work runs in a thread; this coroutine yields to the executor until it is done.
        """
        done = Future()
        threading.Thread(target=self._enrol, args=(request, done), daemon=True).start()
        try:
            windows = await done
        except (ValueError, OSError) as err:
            self.diagnostics.counters['enroll_refused'] += 1
            self.get_logger().warning(f'enrolment of {request.label!r} refused: {err}')
            response.success, response.message = False, str(err)
            return response
        self.diagnostics.counters['enrolled'] += 1
        self.publish_class_set()
        response.success, response.windows = True, windows
        response.message = (f'added {request.label.strip()!r} from {windows} windows; classes '
                            f'{self.classifier.labels}; saved to {self.enrolled_path()}')
        self.get_logger().info(response.message)
        return response

    def _enrol(self, request, done: Future) -> None:
        """Worker: embed the span, save the model, swap the classifier; report through `done`."""
        try:
            with self._enrolling:
                classifier, windows = enrol_span(
                    self.classifier, self.buffer, request.label, request.verb,
                    stamp_to_ns(request.start), stamp_to_ns(request.end),
                    self.windows.min_frames, self.params['max_missing_fraction'])
                classifier.save(self.enrolled_path())
                self.classifier = classifier  # one reference: a window sees old or new
            done.set_result(windows)
        except Exception as err:  # handed to the service coroutine, which answers with it
            done.set_exception(err)
        self._enrolled_wake.trigger()  # wake the executor to resume the service coroutine

    def publish_class_set(self) -> None:
        """Publish the class labels with their verbs and synonyms (latched)."""
        named = {a.label: (a.verb, a.synonyms) for a in load_activities()}
        named.update({label: (verb, synonyms) for label, verb, synonyms in
                      self.classifier.verbs()})
        msg = ActivitySet(labels=self.classifier.labels)
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.verbs = [named.get(label, (label, ()))[0] for label in msg.labels]
        msg.synonyms = [','.join(named.get(label, (label, ()))[1]) for label in msg.labels]
        self.class_set_publisher.publish(msg)

    def parameters_changed(self, changed) -> None:
        """Restart the windows for new durations only; other rules apply to the next window."""
        if changed.keys() & {'window_duration', 'hop'}:
            self.windows = self._windows()
            return
        self.windows.min_frames = self._min_frames()
        self.windows.max_missing_fraction = self.params['max_missing_fraction']
        self.windows.max_frames = self.params['max_buffered_frames']

    def health(self):
        """Level, message and key-values for /diagnostics."""
        counters = self.diagnostics.counters
        bad = sum(v for k, v in counters.items() if k.startswith('bad_'))
        level = WARN if bad else OK
        return level, f'{counters["windows_classified"]} windows classified, {bad} bad inputs', {
            'model': self.model.config['name'], 'backend': self.params['backend'],
            'classes': ','.join(self.classifier.labels),
            'enroll_buffered_frames': str(len(self.buffer)),
            'window_duration_s': str(self.windows.window_duration),
            'hop_s': str(self.windows.hop), 'buffered_frames': str(len(self.windows)),
            'frames_over_buffer_cap': str(self.windows.evicted)}


def main(args=None):
    """Run the vision_classifier node; exit 1 with a message when the model cannot be loaded."""
    run_node(VisionNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
