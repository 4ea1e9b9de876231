"""The graph of one window (SPEC 3 "Graph of one window"): node features and fixed topology.

Nodes are the 25 joints x n_frames time steps, numbered `t * 25 + j`. Edges never change: spatial
edges are the 24 BODY_25 bones in both directions inside each frame, temporal edges link every
joint to itself in the previous and next step. Edge feature = one-hot type, temporal (1, 0),
spatial (0, 1). Input globals are zeros: the thesis fed the one-hot label there, which leaks the
answer. The node features are in `features.py`.
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from avar_ros.core.skeleton.body25 import BODY_25, NUM_JOINTS

NUM_NODE_FEATURES = 9  # position (3), RMS velocity (3), RMS acceleration (3)
TEMPORAL, SPATIAL = 0, 1  # edge type index = position of the 1 in the one-hot edge feature
NUM_EDGE_TYPES = 2


@dataclass(frozen=True)
class GraphTopology:
    """Fixed edges of the window graph for one n_frames.

    Attributes:
        n_frames: time steps.
        senders, receivers: (E,) int64 node indices, edges sorted by receiver.
        edge_types: (E,) int64, TEMPORAL or SPATIAL.
        in_degree: (N,) float32 number of edges arriving at each node (>= 1).
        message_index: (E,) int64 row `sender * 2 + type` of each edge in a per-(node, type) table.
        incoming: (N, K) int64 message_index of each node's K = max in-degree incoming edges,
            padded with 2N (a zero row appended to the table), for a gather-and-sum aggregation.
    """

    n_frames: int
    senders: np.ndarray
    receivers: np.ndarray
    edge_types: np.ndarray
    in_degree: np.ndarray
    message_index: np.ndarray
    incoming: np.ndarray

    @property
    def num_nodes(self) -> int:
        """Joints x time steps."""
        return self.n_frames * NUM_JOINTS

    @property
    def num_edges(self) -> int:
        """Spatial plus temporal edges."""
        return len(self.senders)

    def edge_features(self) -> np.ndarray:
        """Return the (E, 2) float32 one-hot edge features."""
        return np.eye(NUM_EDGE_TYPES, dtype=np.float32)[self.edge_types]


@lru_cache(maxsize=8)
def topology(n_frames: int) -> GraphTopology:
    """Return the (cached) topology of a window of `n_frames` time steps.

    Raises:
        ValueError: n_frames < 2 (no temporal edges, no velocities).
    """
    if n_frames < 2:
        raise ValueError(f'n_frames must be >= 2, got {n_frames}')
    bones = BODY_25.bone_array()
    steps = np.arange(n_frames)[:, None] * NUM_JOINTS
    spatial = np.concatenate([
        np.stack([(steps + bones[:, 0]).ravel(), (steps + bones[:, 1]).ravel()], 1),
        np.stack([(steps + bones[:, 1]).ravel(), (steps + bones[:, 0]).ravel()], 1)])
    here = (np.arange(n_frames - 1)[:, None] * NUM_JOINTS + np.arange(NUM_JOINTS)).ravel()
    temporal = np.concatenate([np.stack([here, here + NUM_JOINTS], 1),
                               np.stack([here + NUM_JOINTS, here], 1)])
    edges = np.concatenate([temporal, spatial])
    types = np.concatenate([np.full(len(temporal), TEMPORAL), np.full(len(spatial), SPATIAL)])
    order = np.lexsort((edges[:, 0], edges[:, 1]))  # by receiver, then sender
    edges, types = edges[order], types[order]
    num_nodes = n_frames * NUM_JOINTS
    degree = np.bincount(edges[:, 1], minlength=num_nodes)
    offsets = np.concatenate([[0], np.cumsum(degree)[:-1]])
    message_index = edges[:, 0] * NUM_EDGE_TYPES + types
    incoming = np.full((num_nodes, degree.max()), num_nodes * NUM_EDGE_TYPES)
    slot = np.arange(len(edges)) - offsets[edges[:, 1]]
    incoming[edges[:, 1], slot] = message_index
    arrays = [edges[:, 0], edges[:, 1], types, degree.astype(np.float32), message_index,
              incoming]
    arrays = [a if a.dtype == np.float32 else a.astype(np.int64) for a in arrays]
    for array in arrays:
        array.setflags(write=False)
    return GraphTopology(n_frames, *arrays)
