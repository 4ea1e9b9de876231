"""Graph of one window: fixed topology and the 9 node features, against hand-computed values."""
import numpy as np
import pytest

from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX
from avar_ros.core.vision.graph import node_features, SPATIAL, TEMPORAL, topology


@pytest.mark.parametrize('n_frames', [2, 10, 15])
def test_edge_counts_are_bones_both_ways_per_frame_plus_temporal_links(n_frames):
    topo = topology(n_frames)
    assert np.sum(topo.edge_types == SPATIAL) == 24 * 2 * n_frames
    assert np.sum(topo.edge_types == TEMPORAL) == 25 * 2 * (n_frames - 1)
    assert topo.num_nodes == 25 * n_frames


def test_spatial_edges_are_the_body25_bones_in_every_frame():
    topo = topology(3)
    spatial = topo.edge_types == SPATIAL
    pairs = {(s, r) for s, r in zip(topo.senders[spatial], topo.receivers[spatial])}
    expected = {(t * 25 + a, t * 25 + b) for t in range(3) for a, b in BODY_25.bones}
    expected |= {(r, s) for s, r in expected}
    assert pairs == expected


def test_temporal_edges_link_each_joint_to_itself_one_step_away():
    topo = topology(4)
    temporal = topo.edge_types == TEMPORAL
    s, r = topo.senders[temporal], topo.receivers[temporal]
    assert np.all(s % 25 == r % 25)
    assert np.all(np.abs(s // 25 - r // 25) == 1)


def test_edge_features_are_one_hot_temporal_then_spatial():
    topo = topology(3)
    features = topo.edge_features()
    np.testing.assert_array_equal(features[topo.edge_types == TEMPORAL][0], [1, 0])
    np.testing.assert_array_equal(features[topo.edge_types == SPATIAL][0], [0, 1])


def test_padded_incoming_lists_hold_exactly_the_edges_of_each_receiver():
    topo = topology(5)
    pad = topo.num_nodes * 2
    for node in (0, 1, 8, 60, topo.num_nodes - 1):
        incoming = sorted(i for i in topo.incoming[node] if i != pad)
        assert incoming == sorted(topo.message_index[topo.receivers == node])


def tiny_window():
    """Three frames at 0, 0.5, 1.5 s: body moves +x 1 m/s; the right wrist also +y 2 m/s."""
    stamps = np.array([0.0, 0.5, 1.5])
    joints = np.zeros((3, 25, 4), np.float32)
    joints[..., 2] = np.arange(25) * 0.1
    joints[..., 0] = stamps[:, None]
    joints[:, JOINT_INDEX['RWrist'], 1] = 2.0 * stamps
    joints[..., 3] = 1.0
    return stamps, joints


def test_features_are_position_body_velocity_and_joint_velocity():
    stamps, joints = tiny_window()
    f = node_features(stamps, joints).reshape(3, 25, 9)
    np.testing.assert_allclose(f[..., :3], joints[..., :3])
    np.testing.assert_allclose(f[..., 3:6], np.broadcast_to([1.0, 0, 0], (3, 25, 3)), atol=1e-6)
    wrist = JOINT_INDEX['RWrist']
    np.testing.assert_allclose(f[:, wrist, 6:], [[0, 2, 0]] * 3, atol=1e-6)
    others = np.delete(np.arange(25), wrist)
    np.testing.assert_allclose(f[:, others, 6:], 0.0, atol=1e-6)


def test_velocities_are_finite_differences_over_uneven_stamps():
    stamps, joints = tiny_window()
    nose = JOINT_INDEX['Nose']
    joints[:, nose, 1] = [0.0, 1.0, 1.5]  # nose y
    f = node_features(stamps, joints).reshape(3, 25, 9)
    # one-sided: 1.0 / 0.5; central: (1.5 - 0) / 1.5; one-sided: 0.5 / 1.0
    np.testing.assert_allclose(f[:, nose, 7], [2.0, 1.0, 0.5], atol=1e-6)


def test_body_velocity_is_that_of_the_neck_midhip_midpoint():
    stamps, joints = tiny_window()
    joints[:, JOINT_INDEX['Neck'], 1] += 3.0 * stamps  # neck y 3 m/s, mid-hip still
    f = node_features(stamps, joints).reshape(3, 25, 9)
    np.testing.assert_allclose(f[:, :, 4], 1.5, atol=1e-6)


def test_undetected_joint_moves_with_the_body_and_has_no_own_velocity():
    stamps, joints = tiny_window()
    joints[:, JOINT_INDEX['LHeel'], 3] = 0.0
    f = node_features(stamps, joints).reshape(3, 25, 9)
    heel = f[:, JOINT_INDEX['LHeel']]
    centre = joints[:, [1, 8], :3].mean(1)
    np.testing.assert_allclose(heel[:, :3], centre, atol=1e-6)
    np.testing.assert_allclose(heel[:, 6:], 0.0, atol=1e-6)


def test_batched_windows_give_the_features_of_each_window():
    stamps, joints = tiny_window()
    other = joints * 1.3
    batch = node_features(np.stack([stamps, stamps * 2]), np.stack([joints, other]))
    np.testing.assert_allclose(batch[0], node_features(stamps, joints), atol=1e-6)
    np.testing.assert_allclose(batch[1], node_features(stamps * 2, other), atol=1e-6)
