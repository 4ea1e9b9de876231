"""markers: draws the refined skeleton and the current activity for RViz (/avar/markers).

A thin visualisation node apart from inference (as yolo_ros' debug_node): the inference nodes
never draw. Per skeleton it publishes one MarkerArray in the skeleton's frame and with its stamp:
bones (LINE_LIST), joints (SPHERE_LIST) and the activity text above the head (TEXT_VIEW_FACING).
"""
import math

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point
from rclpy.node import Node
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from avar_msgs.msg import Activity, SkeletonStamped
from avar_ros.core.activities import load_activities
from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.core.visualization.markers import (activity_colour, activity_text,
                                                 skeleton_drawing, UP_AXES)
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import skeleton_to_array, stamp_to_ns
from avar_ros.ros.diagnostics import NodeDiagnostics, OK, ReasonLogger, WARN
from avar_ros.ros.params import at_least, greater_than, NodeParameters, one_of, Param
from avar_ros.ros.spin import run_node

NODE_NAME = 'markers'
BONES, JOINTS, TEXT = 'avar/bones', 'avar/joints', 'avar/activity'  # marker namespaces
PARAMETERS = (
    Param('activities_file', '', 'activities YAML whose order gives each activity its colour; '
          'empty = the installed config/activities.yaml', read_only=True),
    Param('lifetime', 0.5, 'seconds a marker stays without a newer skeleton (stale ones vanish)',
          greater_than(0.0)),
    Param('joint_diameter', 0.05, 'metres: diameter of the joint spheres', greater_than(0.0)),
    Param('bone_width', 0.02, 'metres: width of the bone lines', greater_than(0.0)),
    Param('text_height', 0.12, 'metres: height of the activity text', greater_than(0.0)),
    Param('text_offset', 0.3, 'metres from the head to the activity text, along up_axis',
          at_least(0.0)),
    Param('up_axis', '-y', "up in the skeleton's frame: '-y' in a camera optical frame, '+z' in "
          'a base or map frame', one_of(list(UP_AXES))),
    Param('pixel_scale', 0.001, 'metres per pixel for 2D skeletons, drawn in the z = 0 plane of '
          'their frame (x = u, y = v scaled); 0 = skip 2D skeletons', at_least(0.0)),
    Param('activity_timeout', 5.0, 'seconds of stamp time after which an activity is no longer '
          'shown above the skeleton', greater_than(0.0)),
)


def colour(rgb, alpha: float = 1.0) -> ColorRGBA:
    """Return an std_msgs/ColorRGBA from an (r, g, b) tuple in [0, 1]."""
    return ColorRGBA(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(alpha))


def points(array) -> list:
    """Return geometry_msgs/Point objects of an (N, 3) array."""
    return [Point(x=float(x), y=float(y), z=float(z)) for x, y, z in array]


class MarkersNode(Node):
    """Subscribes the refined skeleton and the activity, publishes the RViz MarkerArray."""

    def __init__(self, **kwargs):
        """Declare parameters, read the class list, create the topics."""
        super().__init__(NODE_NAME, **kwargs)
        self.params = NodeParameters(self, PARAMETERS)
        self.labels = [c.label for c in load_activities(self.params['activities_file'] or None)]
        self.activity = None  # (stamp ns, label, confidence) of the newest /avar/activity
        self.diagnostics = NodeDiagnostics(self, self.health)
        self.warnings = ReasonLogger(self.get_logger())
        self.publisher = self.create_publisher(MarkerArray, topics.MARKERS, qos.RESULTS)
        self.create_subscription(SkeletonStamped, topics.REFINED_SKELETON,
                                 self.skeleton_callback, qos.SENSOR)
        self.create_subscription(Activity, topics.ACTIVITY, self.activity_callback,
                                 qos.RESULTS)

    def activity_callback(self, msg: Activity) -> None:
        """Remember the newest activity for the text above the head."""
        self.diagnostics.counters['activities_in'] += 1
        if not math.isfinite(msg.confidence) or not msg.label:
            return self._bad('activity', f'activity {msg.label!r} with confidence '
                                         f'{msg.confidence}')
        self.activity = (stamp_to_ns(msg.header.stamp), msg.label, float(msg.confidence))

    def skeleton_callback(self, msg: SkeletonStamped) -> None:
        """Draw one refined skeleton with the current activity."""
        counters = self.diagnostics.counters
        counters['skeletons_in'] += 1
        joints = skeleton_to_array(msg.skeleton)
        if joints.shape != (NUM_JOINTS, 4):
            return self._bad('wrong_joint_count', f'{len(joints)} keypoints, need {NUM_JOINTS}')
        if not msg.header.frame_id:
            return self._bad('empty_frame_id', 'skeleton without frame_id: RViz cannot place it')
        scale = 1.0 if msg.is_3d else self.params['pixel_scale']
        if scale == 0.0:
            counters['skipped_2d'] += 1
            return
        with self.diagnostics.timer:
            try:
                drawing = skeleton_drawing(joints, scale, self.params['up_axis'],
                                           self.params['text_offset'])
            except ValueError as err:
                return self._bad('non_finite', str(err))
            self.publisher.publish(self.marker_array(msg.header, drawing))
        counters['marker_arrays_out'] += 1

    def marker_array(self, header, drawing) -> MarkerArray:
        """Build the bones, joints and text markers; a part with nothing to show is deleted."""
        p = self.params
        shown = self._current_label(stamp_to_ns(header.stamp))
        rgb = activity_colour(shown and shown[0], self.labels)
        bones, joints, text = (self._marker(header, ns, kind, rgb) for ns, kind in (
            (BONES, Marker.LINE_LIST), (JOINTS, Marker.SPHERE_LIST),
            (TEXT, Marker.TEXT_VIEW_FACING)))
        if drawing is None:  # no joint detected
            for marker in (bones, joints, text):
                marker.action = Marker.DELETE
            return MarkerArray(markers=[bones, joints, text])
        bones.scale.x = p['bone_width']
        bones.points = points(drawing.bones)
        bones.action = Marker.ADD if bones.points else Marker.DELETE
        joints.scale.x = joints.scale.y = joints.scale.z = p['joint_diameter']
        joints.points = points(drawing.joints)
        text.scale.z = p['text_height']
        (text.pose.position,) = points([drawing.text_anchor])
        text.text = activity_text(*shown) if shown else ''
        text.action = Marker.ADD if shown else Marker.DELETE
        return MarkerArray(markers=[bones, joints, text])

    def _marker(self, header, ns: str, kind: int, rgb) -> Marker:
        """An ADD marker of `kind` in `header`'s frame and stamp, with the node's lifetime."""
        lifetime = seconds_to_ns(self.params['lifetime'])
        marker = Marker(header=header, ns=ns, id=0, type=kind, action=Marker.ADD,
                        color=colour(rgb), lifetime=Duration(sec=lifetime // NS_PER_S,
                                                             nanosec=lifetime % NS_PER_S))
        marker.pose.orientation.w = 1.0
        return marker

    def _current_label(self, stamp: int):
        """(label, confidence) of the activity to show at `stamp`, or None when none is recent."""
        if self.activity is None:
            return None
        when, label, confidence = self.activity
        if abs(stamp - when) > seconds_to_ns(self.params['activity_timeout']):
            return None
        return label, confidence

    def _bad(self, reason: str, detail: str) -> None:
        self.diagnostics.counters[f'bad_{reason}'] += 1
        self.warnings.warning(reason, f'input dropped ({reason}): {detail}')

    def health(self):
        """Level, message and key-values for /diagnostics."""
        counters = self.diagnostics.counters
        bad = sum(v for k, v in counters.items() if k.startswith('bad_'))
        level = WARN if bad or self.params.invalid_count else OK
        return level, f'{counters["marker_arrays_out"]} marker arrays, {bad} bad inputs', {
            'invalid_parameters': str(self.params.invalid_count)}


def main(args=None):
    """Run the markers node until Ctrl-C or shutdown."""
    run_node(MarkersNode, NODE_NAME, args)


if __name__ == '__main__':
    main()
