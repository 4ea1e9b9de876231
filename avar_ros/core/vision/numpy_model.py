"""The graph network in numpy (inference only): the same weights as the torch model, without torch.

Importing torch costs a node ~190 MB of resident memory; this path keeps vision_node lean.
Normalisation uses per-row statistics (LayerNorm, one-group GroupNorm), dropout is the identity,
and the 3x3 convolutions of the tiny TabCNN images are unrolled into dense matrices. An NMLP's
LayerNorm is folded into the linear maps around it (`NumpyNMLP`), which leaves a row scale, an
offset and the ReLU of the 7 elementwise passes of a plain LayerNorm and ReLU.
"""
from typing import Dict, List, Mapping

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.config import AGGREGATIONS, block_sizes
from avar_ros.core.vision.graph import NUM_EDGE_TYPES, topology

NORM_EPS = 1e-5  # torch.nn.LayerNorm / GroupNorm default
GAIN_FLOOR = 1e-12  # |gain| below it is taken as it (a gain of exactly 0 stays finite)


def _linear(weights: Mapping[str, np.ndarray], layer: str):
    """Return (W^T, b) of a linear layer, ready for x @ W^T + b."""
    return (np.ascontiguousarray(weights[f'{layer}.weight'].T, np.float32),
            weights[f'{layer}.bias'].astype(np.float32))


def _relu_(x: np.ndarray) -> np.ndarray:
    """Apply the ReLU in x's own memory; a product with the mask is branch-free, np.maximum not."""
    return np.multiply(x, x > 0.0, out=x)


def _normalise_relu_(x: np.ndarray, gain: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """ReLU(normalised x * gain + shift), computed in x's own memory (x is overwritten).

    The normalisation is zero mean, unit variance per row (LayerNorm / one-group GroupNorm
    without affine); gain and shift are the affine parameters.
    """
    width = x.shape[-1]
    x -= x.sum(-1, keepdims=True) * (1.0 / width)
    variance = np.einsum('...i,...i->...', x, x)[..., None] * (1.0 / width)
    x *= 1.0 / np.sqrt(variance + NORM_EPS)
    x *= gain
    x += shift
    return _relu_(x)


def _rescale_relu_(x: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """ReLU(x / RMS(x) + offset) per row, in x's own memory (x is overwritten).

    The rows of x have zero mean by construction (`NumpyNMLP`), so their RMS is the standard
    deviation LayerNorm divides by.
    """
    mean_square = np.einsum('...i,...i->...', x, x)[..., None]
    x *= 1.0 / np.sqrt(mean_square * (1.0 / x.shape[-1]) + NORM_EPS)
    x += offset
    return _relu_(x)


class NumpyNMLP:
    """NMLP block: (M, size_in) -> (M, size_out), its LayerNorms folded into the linear maps.

    Each hidden layer is ReLU(LayerNorm(x W + b) * gain + shift). Exactly the same function:
    - the columns of W and b are centred (the row mean of x W + b is then 0: no mean to subtract);
    - a column with a negative gain is negated (the normalised value changes sign, the RMS not);
    - ReLU(n * gain + shift) = |gain| ReLU(n + shift / |gain|), and |gain| scales the rows of the
      next linear map.
    """

    def __init__(self, weights: Mapping[str, np.ndarray], prefix: str, layers: int):
        """Collect the weights of block `prefix` and fold its normalisations."""
        self.layers = []
        scale = None  # |gain| of the previous layer, to fold into this layer's rows
        for i in range(layers):
            w, b = _linear(weights, f'{prefix}.layers.{i}.linear')
            if scale is not None:
                w = w * scale[:, None]
            norm = f'{prefix}.layers.{i}.norm'
            gain = weights[f'{norm}.weight'].astype(np.float64)
            sign = np.where(gain < 0, -1.0, 1.0)
            scale = np.maximum(np.abs(gain), GAIN_FLOOR)
            w = (w - w.mean(1, keepdims=True)) * sign
            b = (b - b.mean()) * sign
            offset = weights[f'{norm}.bias'] / scale
            self.layers.append(tuple(a.astype(np.float32) for a in (w, b, offset)))
        w, b = _linear(weights, f'{prefix}.out')
        self.out = ((w * scale[:, None]).astype(np.float32), b)
        self.first = self.layers[0][:2]

    def after(self, x: np.ndarray) -> np.ndarray:
        """Apply the block to the output of its first linear map (`first`), (..., hidden)."""
        lead = x.shape[:-1]
        x = x.reshape(-1, x.shape[-1])  # one matrix product, not one per leading index
        for k, (w, b, offset) in enumerate(self.layers):
            if k:
                x = x @ w
                x += b
            x = _rescale_relu_(x, offset)
        x = x @ self.out[0]
        x += self.out[1]
        return x.reshape(lead + (-1,))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Apply the block."""
        first = x @ self.first[0]
        first += self.first[1]
        return self.after(first)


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
    its unrolled dense matrix (`conv_matrix`). The expansion and the skip map are one linear map
    (`first`, side^2 + size_out columns), so the graph network can split it by input part as it
    splits an NMLP's first layer.
    """

    def __init__(self, weights: Mapping[str, np.ndarray], prefix: str, side: int):
        """Collect the weights of block `prefix` and unroll its convolutions."""
        expand_w, expand_b = _linear(weights, f'{prefix}.expand')
        skip_w = weights[f'{prefix}.skip.weight'].T.astype(np.float32)
        self.first = (np.ascontiguousarray(np.concatenate([expand_w, skip_w], 1)),
                      np.concatenate([expand_b, np.zeros(skip_w.shape[1], np.float32)]))
        self.cells = side * side
        self.convs = []
        for k, size in enumerate((side, side // 2, side // 4)):
            conv, norm = f'{prefix}.convs.{k}.conv', f'{prefix}.convs.{k}.norm'
            w = weights[f'{conv}.weight']
            normed = (size // 2 if k < 2 else size) ** 2  # the first two are pooled before it
            self.convs.append((conv_matrix(w, size),
                               np.tile(weights[f'{conv}.bias'], size * size).astype(np.float32),
                               np.tile(weights[f'{norm}.weight'], normed),
                               np.tile(weights[f'{norm}.bias'], normed), size, len(w)))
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
        return self.after(x @ self.first[0] + self.first[1])

    def after(self, x: np.ndarray) -> np.ndarray:
        """Apply the block to the output of its first linear map (`first`: expansion, skip)."""
        lead = x.shape[:-1]
        x = x.reshape(-1, x.shape[-1])
        skip = x[:, self.cells:]
        x = np.maximum(x[:, :self.cells], 0.0)
        for k, (matrix, bias, gain, shift, side, channels) in enumerate(self.convs):
            x = x @ matrix + bias
            if k < 2:  # the first two convolutions are pooled, before the normalisation
                x = self._pool(x, side, channels)
            x = _normalise_relu_(x, gain, shift)
        x = np.maximum(x @ self.hidden_w + self.hidden_b, 0.0)
        return (x @ self.out[0] + self.out[1] + skip).reshape(lead + (-1,))


class NumpyGraphNetwork:
    """Encode-process-decode forward pass of `graph_network.EncodeProcessDecode` in numpy.

    The same function, evaluated with less work: the first linear map of the message and node
    updates is split by input part, so the encoder states' share is computed once for all steps,
    the global's share once per window instead of once per node, and the edge type's share (one
    row per type) is added to the sender's share instead of a one-hot column per message.
    """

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
        d = config['latent']
        w, self._edge_bias = self.blocks['core_edge'].first
        self._edge_w = {'encoded': w[:d], 'latent': w[d:2 * d],
                        'type': np.ascontiguousarray(w[2 * d:])}  # (2, h): one row per type
        w, self._node_bias = self.blocks['core_node'].first
        self._node_w = {'encoded': w[:d], 'latent_aggregate': w[d:3 * d],
                        'global_encoded': w[3 * d:4 * d], 'global_latent': w[4 * d:]}
        self._node_w = {k: np.ascontiguousarray(v) for k, v in self._node_w.items()}
        self._edge_w = {k: np.ascontiguousarray(v) for k, v in self._edge_w.items()}

    def _core(self, encoded, latent_nodes, encoded_globals, latent_globals, topo):
        """One message-passing step; `encoded` holds the encoder states' (constant) shares."""
        batch, num_nodes, width = latent_nodes.shape
        sender = latent_nodes @ self._edge_w['latent']
        sender += encoded['edge']
        table = self.blocks['core_edge'].after(sender[:, :, None] + self._edge_w['type'])
        table = table.reshape(batch, num_nodes * NUM_EDGE_TYPES, -1)
        table = np.concatenate([table, np.zeros_like(table[:, :1])], 1)  # the padding row
        aggregate = np.take(table, topo.incoming[:, 0], axis=1)
        for slot in topo.incoming.T[1:]:  # slot by slot: faster than one gather and a sum
            aggregate += np.take(table, slot, axis=1)
        if self.aggregation == 'avg':
            aggregate *= 1.0 / topo.in_degree[None, :, None]
        node_global = (encoded['node_global'] + latent_globals @ self._node_w['global_latent'])
        pre = np.concatenate([latent_nodes, aggregate], -1) @ self._node_w['latent_aggregate']
        pre += encoded['node']
        pre += node_global[:, None]
        nodes = self.blocks['core_node'].after(pre)
        per_joint = nodes.reshape(batch, -1, NUM_JOINTS, nodes.shape[-1])  # pooled over time
        pooled = per_joint.sum(1).reshape(batch, -1)
        if self.aggregation == 'avg':
            pooled *= 1.0 / per_joint.shape[1]
        globals_ = self.blocks['core_global'](
            np.concatenate([pooled, encoded_globals, latent_globals], -1))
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
        encoded = {
            'edge': encoded_nodes @ self._edge_w['encoded'] + self._edge_bias,
            'node': encoded_nodes @ self._node_w['encoded'],
            'node_global': encoded_globals @ self._node_w['global_encoded'] + self._node_bias}
        latent_nodes, latent_globals = encoded_nodes, encoded_globals
        outputs = []
        for _ in range(self.steps):
            latent_nodes, latent_globals = self._core(encoded, latent_nodes, encoded_globals,
                                                      latent_globals, topo)
            outputs.append(latent_globals)
        return outputs
