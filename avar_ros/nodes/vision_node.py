"""vision_classifier: classifies windows of refined skeletons with the graph-network model."""
from pathlib import Path

import numpy as np
from ament_index_python.packages import get_package_share_directory
from rclpy.node import Node

from avar_msgs.msg import ActivityProbabilities, SkeletonStamped
from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.classifier import BACKENDS, VisionClassifier
from avar_ros.core.vision.window import SlidingWindows
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import probabilities_message, skeleton_to_array, stamp_to_sec
from avar_ros.ros.diagnostics import NodeDiagnostics, OK, ReasonLogger, WARN
from avar_ros.ros.params import at_least, in_range, NodeParameters, one_of, Param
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
    Param('reject_threshold', 0.0, "answer 'unknown' when the best probability is below this",
          in_range(0.0, 1.0)),
)


class VisionNode(Node):
    """Ring buffer of /avar/skeleton; every hop publishes the last window's probabilities."""

    def __init__(self, **kwargs):
        """Load the model (ValueError if it is missing or corrupt), create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS, on_change=self.parameters_changed)
        path = self.params['model_path'] or str(
            Path(get_package_share_directory('avar_ros')) / 'models' / 'vision_default.npz')
        self.classifier = VisionClassifier.load(path, self.params['backend'])
        self.model = self.classifier.model
        self.windows = self._windows()
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.warnings = ReasonLogger(self.get_logger())
        self.publisher = self.create_publisher(ActivityProbabilities, topics.VISION_PROBABILITIES,
                                               qos.RESULTS)
        self.create_subscription(SkeletonStamped, topics.REFINED_SKELETON,
                                 self.skeleton_callback, qos.SENSOR)
        self.get_logger().info(
            f'{path}: {self.model.config["name"]}, {len(self.model.classes)} classes, '
            f'{self.windows.window_duration} s windows every {self.windows.hop} s, '
            f'{self.params["backend"]} backend')

    def _windows(self) -> SlidingWindows:
        p = self.params
        return SlidingWindows(p['window_duration'] or self.model.window_duration,
                              p['hop'] or self.model.hop,
                              p['min_frames'] or self.model.info.get('options', {}).get(
                                  'min_frames') or 8,
                              p['max_missing_fraction'])

    def skeleton_callback(self, msg: SkeletonStamped) -> None:
        """Buffer one skeleton; classify and publish when it completes a window."""
        counters = self.diagnostics.counters
        counters['frames_in'] += 1
        stamp, joints = stamp_to_sec(msg.header.stamp), skeleton_to_array(msg.skeleton)
        if joints.shape != (NUM_JOINTS, 4):
            return self._bad('wrong_joint_count', f'{len(joints)} keypoints, need {NUM_JOINTS}')
        if not np.all(np.isfinite(joints)):
            return self._bad('non_finite', 'NaN or infinite keypoint')
        if msg.is_3d != self.model.is_3d:
            return self._bad('wrong_dimension', f'is_3d={msg.is_3d}, model: {self.model.is_3d}')
        if len(self.windows) and stamp < self.windows.newest - self.windows.window_duration:
            counters['time_jumped_back'] += 1  # a replay restarted: start over
            self.windows.reset()
        try:
            window = self.windows.push(stamp, joints)
        except ValueError as err:
            return self._bad('stamp_not_increasing', str(err))
        if window is None:
            return
        if window.skip_reason:
            counters[f'skipped_{window.skip_reason}'] += 1
            return
        with self.diagnostics.timer:
            prediction = self.classifier.predict(window.stamps, window.joints,
                                                 self.params['reject_threshold'])
        self.publisher.publish(probabilities_message(prediction, window.end, window.start,
                                                     'vision', msg.header.frame_id))
        counters['windows_classified'] += 1

    def _bad(self, reason: str, detail: str) -> None:
        self.diagnostics.counters[f'bad_{reason}'] += 1
        self.warnings.warning(reason, f'skeleton dropped ({reason}): {detail}')

    def parameters_changed(self, changed) -> None:
        """Restart the windows with the new durations or skip rules."""
        self.windows = self._windows()

    def health(self):
        """Level, message and key-values for /diagnostics."""
        counters = self.diagnostics.counters
        bad = sum(v for k, v in counters.items() if k.startswith('bad_'))
        level = WARN if bad or self.params.invalid_count else OK
        return level, f'{counters["windows_classified"]} windows classified, {bad} bad inputs', {
            'model': self.model.config['name'], 'backend': self.params['backend'],
            'window_duration_s': str(self.windows.window_duration),
            'hop_s': str(self.windows.hop), 'invalid_parameters': str(self.params.invalid_count)}


def main(args=None):
    """Run the vision_classifier node; exit 1 with a message when the model cannot be loaded."""
    run_node(VisionNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
