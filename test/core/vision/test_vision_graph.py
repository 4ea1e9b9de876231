"""Graph of one window: the fixed topology (the node features are in test_vision_features.py)."""
import numpy as np
import pytest

from avar_ros.core.skeleton.body25 import BODY_25
from avar_ros.core.vision.graph import SPATIAL, TEMPORAL, topology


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
