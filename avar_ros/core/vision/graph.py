"""The graph of one window (SPEC 3 "Graph of one window"): node features and fixed topology.

Nodes are the 25 joints x n_frames time steps, numbered `t * 25 + j`. Edges never change: spatial
edges are the 24 BODY_25 bones in both directions inside each frame, temporal edges link every
joint to itself in the previous and next step. Edge feature = one-hot type, temporal (1, 0),
spatial (0, 1). Input globals are zeros: the thesis fed the one-hot label there, which leaks the
answer.
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from avar_ros.core.skeleton.body25 import BODY_25, NUM_JOINTS

NUM_NODE_FEATURES = 9  # position (3), body velocity (3), joint velocity (3)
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


def body_centre(joints: np.ndarray) -> np.ndarray:
    """Return the body's central axis point per frame: mean of the detected Neck and MidHip.

    Falls back to the mean of all detected joints of the frame, then to the origin.

    Args:
        joints: (..., 25, 4) x, y, z, confidence.

    Returns:
        (..., 3) positions.
    """
    detected = (joints[..., 3] > 0.0).astype(np.float32)
    centre_mask = np.zeros(NUM_JOINTS, np.float32)
    centre_mask[list(BODY_25.centre)] = 1.0
    out = np.zeros(joints.shape[:-2] + (3,), np.float32)
    for mask in (detected, detected * centre_mask):  # the centre joints, where seen, win
        weight = mask.sum(-1, keepdims=True)
        mean = (joints[..., :3] * mask[..., None]).sum(-2) / np.maximum(weight, 1.0)
        out = np.where(weight > 0, mean, out)
    return out


def time_derivative(values: np.ndarray, stamps: np.ndarray) -> np.ndarray:
    """Return d values / dt: central differences inside, one-sided at both ends.

    Args:
        values: (..., T, K, 3).
        stamps: (..., T) seconds, strictly increasing.

    Returns:
        (..., T, K, 3) per second.
    """
    steps = np.arange(values.shape[-3])
    low, high = np.maximum(steps - 1, 0), np.minimum(steps + 1, len(steps) - 1)
    dt = (stamps[..., high] - stamps[..., low])[..., None, None]
    return (values[..., high, :, :] - values[..., low, :, :]) / dt


def node_features(stamps: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """Return the 9 node features of resampled windows.

    Velocities are finite differences over the stamps (central inside, one-sided at the ends), in
    units per second. An undetected joint (confidence 0) sits at the body centre of its frame, so
    it moves with the body and has no joint velocity of its own.

    Args:
        stamps: (..., T) seconds, strictly increasing along the last axis, T >= 2.
        joints: (..., T, 25, 4) x, y, z, confidence.

    Returns:
        (..., T * 25, 9) float32: position, body velocity, joint velocity; node t * 25 + j.
    """
    stamps = np.asarray(stamps, np.float64)
    joints = np.asarray(joints, np.float32)
    centre = body_centre(joints)[..., None, :]
    position = np.where(joints[..., 3:] > 0.0, joints[..., :3], centre)
    body_velocity = np.broadcast_to(time_derivative(centre, stamps), position.shape)
    velocity = time_derivative(position, stamps)
    features = np.concatenate([position, body_velocity, velocity - body_velocity], -1)
    return features.reshape(joints.shape[:-3] + (-1, NUM_NODE_FEATURES)).astype(np.float32)
