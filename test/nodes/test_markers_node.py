"""markers_node as an installed process over Fast DDS, judged by the MarkerArrays it publishes."""
import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from ros_harness import CONFIG, NodeProcess, RosProbe
from visualization_msgs.msg import Marker, MarkerArray

from avar_msgs.msg import Activity, Keypoint, SkeletonStamped
from avar_ros.core.stamps import NS_PER_S
from avar_ros.ros import qos, topics
from avar_ros.ros.conversions import array_to_skeleton, ns_to_stamp

pytestmark = pytest.mark.ros
PARAMS = ['--params-file', str(CONFIG / 'markers.yaml')]
EPOCH = 1_780_000_000 * NS_PER_S + 246_813_579  # ns: today's epoch with odd nanoseconds
FEET = [11, 14, 19, 20, 21, 22, 23, 24]  # ankles, toes, heels: behind the table, undetected
STIR = (0.84, 0.15, 0.16)  # PALETTE[3]: stir is the 4th class of config/activities.yaml
GREY = (0.75, 0.75, 0.75)


def person():
    """A standing person 2 m in front of the camera, feet undetected (OpenPose zeros)."""
    s = np.zeros((25, 4), np.float32)
    s[:, 0] = np.linspace(-0.3, 0.3, 25)
    s[:, 1] = np.linspace(-0.8, 0.6, 25)
    s[:, 2] = 2.0
    s[:, 3] = 0.8
    s[FEET] = 0.0
    return s


def skeleton(t, joints, is_3d=True, frame_id='head_camera'):
    """A SkeletonStamped at t seconds after EPOCH."""
    msg = SkeletonStamped(is_3d=is_3d, skeleton=array_to_skeleton(joints))
    msg.header.stamp = ns_to_stamp(EPOCH + int(t * NS_PER_S))
    msg.header.frame_id = frame_id
    return msg


def activity(t, label, confidence):
    """An /avar/activity answer stamped t seconds after EPOCH."""
    msg = Activity(label=label, confidence=confidence)
    msg.header.stamp = ns_to_stamp(EPOCH + int(t * NS_PER_S))
    return msg


def parts(array: MarkerArray):
    """Map namespace -> marker."""
    return {m.ns: m for m in array.markers}


def xyz(marker):
    return np.array([(p.x, p.y, p.z) for p in marker.points]).reshape(-1, 3)


def rgb(marker):
    return pytest.approx((marker.color.r, marker.color.g, marker.color.b), abs=1e-6)


def counters(diagnostics):
    status = [s for a in diagnostics for s in a.status if s.name == 'markers']
    return {kv.key: kv.value for kv in status[-1].values} if status else {}


def draw_until(probe, out, skeletons, t, joints, predicate, timeout=5.0):
    """Publish the skeleton at t, t + 0.1 s, ... until a MarkerArray satisfies `predicate`."""
    def seen():
        return any(predicate(parts(a)) for a in out)
    for i in range(int(timeout / 0.1)):
        skeletons.publish(skeleton(t + 0.1 * i, joints))
        if probe.spin_until(seen, 0.1):
            return next(parts(a) for a in out if predicate(parts(a)))
    raise AssertionError(f'no such MarkerArray in {len(out)}')


def connect(probe, node):
    """Return (marker arrays, diagnostics, skeleton publisher, activity publisher) once matched."""
    out = probe.collect(MarkerArray, topics.MARKERS, qos.RESULTS)
    diagnostics = probe.collect(DiagnosticArray, topics.DIAGNOSTICS, 10)
    skeletons = probe.node.create_publisher(SkeletonStamped, topics.REFINED_SKELETON, qos.SENSOR)
    activities = probe.node.create_publisher(Activity, topics.ACTIVITY, qos.RESULTS)
    assert probe.wait_for_subscribers(skeletons) and probe.wait_for_subscribers(
        activities) and probe.wait_for_publishers(topics.MARKERS), node.output()
    probe.spin_for(0.3)
    return out, diagnostics, skeletons, activities


def test_skeleton_and_activity_are_drawn_without_undetected_joints(domain_id):
    with NodeProcess('markers_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, skeletons, activities = connect(probe, node)
        joints = person()
        sent = skeleton(0.0, joints)
        skeletons.publish(sent)
        assert probe.spin_until(lambda: len(out) == 1, 5.0), node.output()
        bones, spheres, text = (parts(out[0])[ns] for ns in
                                ('avar/bones', 'avar/joints', 'avar/activity'))
        for marker in (bones, spheres, text):
            assert marker.header.frame_id == 'head_camera' and marker.id == 0
            assert (marker.header.stamp.sec, marker.header.stamp.nanosec) == (
                sent.header.stamp.sec, sent.header.stamp.nanosec)
            assert (marker.lifetime.sec, marker.lifetime.nanosec) == (0, 500_000_000)
        assert bones.type == Marker.LINE_LIST and bones.action == Marker.ADD
        assert spheres.type == Marker.SPHERE_LIST and spheres.action == Marker.ADD
        # 24 bones, 8 of which touch an undetected foot joint; 17 of 25 joints detected
        assert len(bones.points) == 2 * 16 and len(spheres.points) == 17
        detected = np.delete(joints[:, :3], FEET, axis=0)
        np.testing.assert_allclose(xyz(spheres), detected, atol=1e-6)
        assert not np.any(np.all(xyz(bones) == 0.0, axis=1))  # nothing at the origin
        assert all(any(np.allclose(p, d, atol=1e-6) for d in detected) for p in xyz(bones))
        assert bones.scale.x == pytest.approx(0.02) and spheres.scale.z == pytest.approx(0.05)
        assert text.action == Marker.DELETE  # no activity heard yet
        assert rgb(bones) == GREY

        activities.publish(activity(0.5, 'stir', 0.8234))
        drawn = draw_until(probe, out, skeletons, 1.0, joints,
                           lambda m: m['avar/activity'].action == Marker.ADD)
        bones, text = drawn['avar/bones'], drawn['avar/activity']
        assert text.type == Marker.TEXT_VIEW_FACING
        assert text.text == 'stir 0.82' and rgb(text) == STIR and rgb(bones) == STIR
        head = joints[[0, 15, 16, 17, 18, 1], :3].mean(axis=0)  # Nose, eyes, ears, neck
        position = text.pose.position
        np.testing.assert_allclose((position.x, position.y, position.z),
                                   head + (0.0, -0.3, 0.0), atol=1e-6)  # up = -y (optical)

        activities.publish(activity(1.5, 'unknown', 0.31))
        text = draw_until(probe, out, skeletons, 2.0, joints,
                          lambda m: m['avar/activity'].text == 'unknown')['avar/activity']
        assert rgb(text) == GREY

        pixels = person()
        pixels[:, :2] = (640.0, 360.0) + 100.0 * pixels[:, :2]
        pixels[:, 2] = 0.0
        count = len(out)
        skeletons.publish(skeleton(9.0, pixels, is_3d=False))
        assert probe.spin_until(lambda: len(out) == count + 1, 5.0), node.output()
        np.testing.assert_allclose(xyz(parts(out[-1])['avar/joints']),
                                   np.delete(pixels[:, :3], FEET, axis=0) * 0.001, atol=1e-6)


def test_bad_input_is_counted_and_survived(domain_id):
    with NodeProcess('markers_node', domain_id, PARAMS) as node, RosProbe(domain_id) as probe:
        out, diagnostics, skeletons, activities = connect(probe, node)
        short = skeleton(0.0, person())
        short.skeleton.keypoints = short.skeleton.keypoints[:18]
        nan = skeleton(0.1, person())
        nan.skeleton.keypoints[3] = Keypoint(x=math.nan, y=0.0, z=1.0, confidence=0.9)
        nowhere = skeleton(0.2, person(), frame_id='')
        activities.publish(activity(0.0, 'stir', math.nan))
        probe.publish_paced(skeletons, [short, nan, nowhere], 0.05)
        probe.spin_for(0.5)
        assert out == [] and node.alive(), node.output()
        empty = skeleton(0.3, np.zeros((25, 4), np.float32))  # nobody detected: delete all
        skeletons.publish(empty)
        skeletons.publish(skeleton(0.4, person()))
        assert probe.spin_until(lambda: len(out) == 2, 5.0), node.output()
        assert [m.action for m in out[0].markers] == [Marker.DELETE] * 3
        assert len(parts(out[1])['avar/joints'].points) == 17
        assert parts(out[1])['avar/activity'].action == Marker.DELETE  # the NaN one was dropped
        assert probe.spin_until(lambda: counters(diagnostics).get('skeletons_in') == '5', 4.0)
        c = counters(diagnostics)
        assert c['bad_wrong_joint_count'] == c['bad_non_finite'] == '1'
        assert c['bad_empty_frame_id'] == c['bad_activity'] == '1'
        assert c['marker_arrays_out'] == '2'


def test_2d_skeletons_are_skipped_when_pixel_scale_is_zero(domain_id):
    args = PARAMS + ['-p', 'pixel_scale:=0.0']
    with NodeProcess('markers_node', domain_id, args) as node, RosProbe(domain_id) as probe:
        out, diagnostics, skeletons, _ = connect(probe, node)
        probe.publish_paced(skeletons, [skeleton(0.0, person(), is_3d=False),
                                        skeleton(0.1, person())], 0.05)
        assert probe.spin_until(lambda: len(out) == 1, 5.0), node.output()
        assert len(parts(out[0])['avar/joints'].points) == 17
        assert probe.spin_until(lambda: counters(diagnostics).get('skipped_2d') == '1', 4.0)
