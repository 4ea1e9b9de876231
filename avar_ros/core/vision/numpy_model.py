"""The graph network in numpy (inference only): the same weights as the torch model, without torch.

Importing torch costs a node ~190 MB of resident memory; this path keeps vision_node lean.
BatchNorm (eval mode, running statistics) is folded into the preceding linear or convolution,
dropout is the identity, and the 3x3 convolutions of the tiny TabCNN images are unrolled into dense
matrices.
"""
from typing import Dict, List, Mapping

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.config import AGGREGATIONS, block_sizes
from avar_ros.core.vision.graph import NUM_EDGE_TYPES, topology

BATCH_NORM_EPS = 1e-5  # torch.nn.BatchNorm default


def _folded(weights: Mapping[str, np.ndarray], layer: str, norm: str):
    """Return (W, b) of `layer` with the BatchNorm `norm` after it folded in."""
    w = weights[f'{layer}.weight'].astype(np.float64)
    b = weights[f'{layer}.bias'].astype(np.float64)
    scale = weights[f'{norm}.weight'] / np.sqrt(weights[f'{norm}.running_var'] + BATCH_NORM_EPS)
    w = w * scale.reshape((-1,) + (1,) * (w.ndim - 1))
    b = (b - weights[f'{norm}.running_mean']) * scale + weights[f'{norm}.bias']
    return w.astype(np.float32), b.astype(np.float32)


def _linear(weights: Mapping[str, np.ndarray], layer: str):
    """Return (W^T, b) of a linear layer, ready for x @ W^T + b."""
    return (np.ascontiguousarray(weights[f'{layer}.weight'].T, np.float32),
            weights[f'{layer}.bias'].astype(np.float32))


class NumpyNMLP:
    """NMLP block in eval mode: (M, size_in) -> (M, size_out)."""

    def __init__(self, weights: Mapping[str, np.ndarray], prefix: str, layers: int):
        """Fold the weights of block `prefix`."""
        self.layers = []
        for i in range(layers):
            w, b = _folded(weights, f'{prefix}.layers.{i}.linear', f'{prefix}.layers.{i}.norm')
            self.layers.append((np.ascontiguousarray(w.T), b))
        self.out = _linear(weights, f'{prefix}.out')

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Apply the block."""
        for w, b in self.layers:
            x = np.maximum(x @ w + b, 0.0)
        return x @ self.out[0] + self.out[1]


def conv_unroll_index(side: int, c_in: int, c_out: int):
    """Index arrays that unroll a 3x3 'same' convolution on a side x side image into a matrix.

    Images are channels-last and flattened, (y, x, c). The dense matrix D of shape
    (side * side * c_in, side * side * c_out) has D[rows, cols] = kernel.ravel()[taps] and zeros
    elsewhere, so `image_row @ D` is the convolution (the same as torch's Conv2d, padding 1).

    Returns:
        rows, cols, taps: int64 arrays of equal length.
    """
    y, x, dy, dx, ci, co = np.meshgrid(np.arange(side), np.arange(side), np.arange(3),
                                       np.arange(3), np.arange(c_in), np.arange(c_out),
                                       indexing='ij')
    iy, ix = y + dy - 1, x + dx - 1
    inside = (iy >= 0) & (iy < side) & (ix >= 0) & (ix < side)
    rows = (iy * side + ix) * c_in + ci
    cols = (y * side + x) * c_out + co
    taps = ((co * c_in + ci) * 3 + dy) * 3 + dx
    return rows[inside].ravel(), cols[inside].ravel(), taps[inside].ravel()


def conv_matrix(w: np.ndarray, side: int) -> np.ndarray:
    """Return the dense (side^2 c_in, side^2 c_out) matrix of a (c_out, c_in, 3, 3) kernel."""
    c_out, c_in = w.shape[:2]
    rows, cols, taps = conv_unroll_index(side, c_in, c_out)
    matrix = np.zeros((side * side * c_in, side * side * c_out), np.float32)
    matrix[rows, cols] = w.ravel()[taps]
    return matrix


class NumpyTabCNN:
    """TabCNN block in eval mode: (M, size_in) -> (M, size_out).

    As in the torch block, each convolution of the tiny side x side images is one product with
    its unrolled dense matrix (`conv_matrix`).
    """

    def __init__(self, weights: Mapping[str, np.ndarray], prefix: str, side: int):
        """Fold the weights of block `prefix` and unroll its convolutions."""
        self.expand = _linear(weights, f'{prefix}.expand')
        self.convs = []
        for k, size in enumerate((side, side, side // 2)):
            w, b = _folded(weights, f'{prefix}.convs.{k}.conv', f'{prefix}.convs.{k}.norm')
            self.convs.append((conv_matrix(w, size), np.tile(b, size * size), size, len(b)))
        self.hidden_w, self.hidden_b = _linear(weights, f'{prefix}.hidden')
        self.out = _linear(weights, f'{prefix}.out')

    @staticmethod
    def _pool(x: np.ndarray, side: int, channels: int) -> np.ndarray:
        """2x2 max-pool of flattened channels-last images: (M, S*S*c) -> (M, S/2*S/2*c)."""
        half = side // 2
        rows = x.reshape(len(x), half, 2, half, 2 * channels)
        rows = np.maximum(rows[:, :, 0], rows[:, :, 1])  # (M, S/2, S/2, 2c): x pairs side by side
        return np.maximum(rows[..., :channels], rows[..., channels:]).reshape(len(x), -1)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Apply the block."""
        x = np.maximum(x @ self.expand[0] + self.expand[1], 0.0)
        for k, (matrix, bias, side, channels) in enumerate(self.convs):
            x = np.maximum(x @ matrix + bias, 0.0)
            if k > 0:
                x = self._pool(x, side, channels)
        x = np.maximum(x @ self.hidden_w + self.hidden_b, 0.0)
        return x @ self.out[0] + self.out[1]


class NumpyGraphNetwork:
    """Encode-process-decode forward pass of `graph_network.EncodeProcessDecode` in numpy."""

    def __init__(self, config: Mapping, num_classes: int, weights: Mapping[str, np.ndarray]):
        """Build from a resolved configuration and the torch state_dict arrays (names as torch)."""
        if config['aggregation'] not in AGGREGATIONS:
            raise ValueError(f'aggregation must be one of {list(AGGREGATIONS)}, '
                             f'got {config["aggregation"]!r}')
        self.steps, self.aggregation = config['steps'], config['aggregation']
        self.blocks: Dict[str, object] = {}
        for name, (role, _, _) in block_sizes(config['latent'], num_classes).items():
            if role == 'linear':
                w, b = _linear(weights, name)
                self.blocks[name] = lambda x, w=w, b=b: x @ w + b
            elif config[role] == 'nmlp':
                self.blocks[name] = NumpyNMLP(weights, name, config['nmlp']['layers'])
            else:
                self.blocks[name] = NumpyTabCNN(weights, name, config['tabcnn']['side'])
        self._types = np.eye(NUM_EDGE_TYPES, dtype=np.float32)

    def _core(self, nodes: np.ndarray, globals_: np.ndarray, topo):
        batch, num_nodes, width = nodes.shape
        table = np.concatenate([
            np.broadcast_to(nodes[:, :, None], (batch, num_nodes, NUM_EDGE_TYPES, width)),
            np.broadcast_to(self._types, (batch, num_nodes, NUM_EDGE_TYPES, NUM_EDGE_TYPES))],
            -1)
        table = self.blocks['core_edge'](table.reshape(-1, width + NUM_EDGE_TYPES))
        table = table.reshape(batch, num_nodes * NUM_EDGE_TYPES, -1)
        table = np.concatenate([table, np.zeros_like(table[:, :1])], 1)  # the padding row
        aggregate = table[:, topo.incoming].sum(2)
        if self.aggregation == 'avg':
            aggregate /= topo.in_degree[None, :, None]
        node_in = np.concatenate([
            nodes, aggregate,
            np.broadcast_to(globals_[:, None], (batch, num_nodes, globals_.shape[-1]))], -1)
        nodes = self.blocks['core_node'](node_in.reshape(batch * num_nodes, -1)).reshape(
            batch, num_nodes, -1)
        pooled = nodes.mean(1) if self.aggregation == 'avg' else nodes.sum(1)
        globals_ = self.blocks['core_global'](np.concatenate([pooled, globals_], -1))
        return nodes, globals_

    def __call__(self, nodes: np.ndarray, globals_: np.ndarray) -> List[np.ndarray]:
        """Run the network.

        Args:
            nodes: (B, N, 9) normalised node features, N = 25 * n_frames.
            globals_: (B, num_classes) input globals (zeros).

        Returns:
            `steps` float32 arrays (B, num_classes): decoded logits after each step.
        """
        return [self.decode(z) for z in self.latent_globals(nodes, globals_)]

    def decode(self, latent_global: np.ndarray) -> np.ndarray:
        """Map (B, d) latent globals to (B, num_classes) logits (the decoder)."""
        return self.blocks['decoder'](np.asarray(latent_global, np.float32))

    def latent_globals(self, nodes: np.ndarray, globals_: np.ndarray) -> List[np.ndarray]:
        """Return the (B, d) latent global after each message-passing step (decoder inputs)."""
        nodes = np.asarray(nodes, np.float32)
        globals_ = np.asarray(globals_, np.float32)
        batch, num_nodes, _ = nodes.shape
        topo = topology(num_nodes // NUM_JOINTS)
        encoded_nodes = self.blocks['encoder_node'](nodes.reshape(batch * num_nodes, -1)).reshape(
            batch, num_nodes, -1)
        encoded_globals = self.blocks['encoder_global'](globals_)
        latent_nodes, latent_globals = encoded_nodes, encoded_globals
        outputs = []
        for _ in range(self.steps):
            latent_nodes, latent_globals = self._core(
                np.concatenate([encoded_nodes, latent_nodes], -1),
                np.concatenate([encoded_globals, latent_globals], -1), topo)
            outputs.append(latent_globals)
        return outputs
