"""pose_refiner: picks the real person among a frame's detections and smooths their skeleton."""
from rclpy.node import Node

from avar_msgs.msg import SkeletonArray, SkeletonStamped
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.pose.selection import SELECTIONS
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, skeleton_to_array, stamp_to_sec
from avar_ros.ros.diagnostics import OK, WARN, NodeDiagnostics, ReasonLogger
from avar_ros.ros.params import NodeParameters, Param, at_least, greater_than, in_range, one_of
from avar_ros.ros.spin import run_node

NODE_NAME = 'pose_refiner'
PARAMETERS = (
    Param('selection', 'robust', "person selection: 'robust' (detected-joint quality + "
          "continuity) or 'thesis' (highest minimum joint confidence)", one_of(SELECTIONS)),
    Param('smoothing_duration', 0.15, 'seconds of the smoothing window (Algorithm 3); 0 = none',
          at_least(0.0)),
    Param('min_joints', 8, "detected joints a skeleton needs to be a candidate ('robust')",
          in_range(1, 25)),
    Param('continuity_radius', 1.0, 'body sizes (RMS spread of the detected joints) the tracked '
          'person may move between frames',
          greater_than(0.0)),
    Param('continuity_margin', 0.5, 'keep the tracked person while its score >= margin x best',
          in_range(0.0, 1.0)),
    Param('max_skeletons', 64, 'frames with more detections are rejected as malformed',
          at_least(1)),
    Param('max_gap', 1.0, 'seconds without a frame after which tracking and smoothing restart',
          greater_than(0.0)),
)


class PoseRefinerNode(Node):
    """Subscribes every detection of a frame, publishes the one refined skeleton."""

    def __init__(self, **kwargs):
        """Declare parameters, build the refiner, create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS, on_change=self.parameters_changed)
        self.refiner = PoseRefiner(**self.params.values)
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.warnings = ReasonLogger(self.get_logger())
        self.publisher = self.create_publisher(SkeletonStamped, topics.REFINED_SKELETON,
                                               qos.SENSOR)
        self.create_subscription(SkeletonArray, topics.OPENPOSE_SKELETONS,
                                 self.skeletons_callback, qos.SENSOR)

    def skeletons_callback(self, msg: SkeletonArray) -> None:
        """Refine one frame; publish the result stamped with the frame's capture time."""
        with self.diagnostics.timer:
            refined = self.refiner.process(
                stamp_to_sec(msg.header.stamp), [skeleton_to_array(s) for s in msg.skeletons],
                [s.person_id for s in msg.skeletons], msg.model)
        stamp = stamp_to_sec(msg.header.stamp)
        for repair, count in self.refiner.last_repairs.items():
            self.warnings.warning(repair, f'frame at {stamp:.3f} s: {count} x {repair} '
                                          '(bad joints blanked, malformed skeletons dropped)')
        if refined is None:
            reason = self.refiner.last_rejection
            self.warnings.warning(reason, f'frame at {stamp:.3f} s gives no skeleton: {reason}')
            return
        out = SkeletonStamped(header=msg.header, is_3d=msg.is_3d,
                              skeleton=array_to_skeleton(refined, self.refiner.last_person_id))
        self.publisher.publish(out)

    def parameters_changed(self, changed) -> None:
        """Rebuild the refiner with the new values, keeping the counters."""
        counters = self.refiner.counters
        self.refiner = PoseRefiner(**self.params.values)
        self.refiner.counters = counters

    def health(self):
        """Level, message and counters for /diagnostics."""
        counters = dict(self.refiner.counters, invalid_parameters=self.params.invalid_count)
        rejected = counters.get('frames_in', 0) - counters.get('frames_out', 0)
        level = WARN if self.params.invalid_count else OK
        message = f'{counters.get("frames_out", 0)} frames refined, {rejected} without output'
        return level, message, {k: str(v) for k, v in counters.items()}


def main(args=None):
    """Run the pose_refiner node until Ctrl-C or shutdown."""
    run_node(PoseRefinerNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
