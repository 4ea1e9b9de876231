"""pose_refiner: picks the real person among a frame's detections and smooths their skeleton."""

from avar_msgs.msg import SkeletonArray, SkeletonStamped
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.pose.selection import SELECTIONS
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, skeleton_to_array, stamp_to_ns
from avar_ros.ros.diagnostics import NodeDiagnostics, OK, ReasonLogger
from avar_ros.ros.guard import GuardedNode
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
    Param('max_gap', 1.0, 'seconds without a frame after which tracking and smoothing restart; '
          'a stamp more than this before the last one restarts them too (the stream started '
          'over), a smaller step back is dropped', greater_than(0.0)),
    Param('nominal_rate', 30.0, 'frames/s the pose estimator sends: longer stamp gaps (up to '
          'max_gap) count frames lost on the way as frames_missing; 0 = do not count',
          at_least(0.0)),
)


class PoseRefinerNode(GuardedNode):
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
                stamp_to_ns(msg.header.stamp), [skeleton_to_array(s) for s in msg.skeletons],
                [s.person_id for s in msg.skeletons], msg.model)
        stamp = stamp_to_ns(msg.header.stamp) * 1e-9  # for the log only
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
        counters = self.refiner.counters
        rejected = counters['frames_in'] - counters['frames_out']
        message = f'{counters["frames_out"]} frames refined, {rejected} without output'
        return OK, message, {k: str(v) for k, v in counters.items()}


def main(args=None):
    """Run the pose_refiner node until Ctrl-C or shutdown."""
    run_node(PoseRefinerNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
