"""ST-GCN (Yan et al. 2018): the anchor a user would pick instead of the graph network.

`avar train vision --arch stgcn` trains it with the graph network's training loop
(`train.Trainer`): same split, same body-frame node features (9 per joint and step), same
augmentation, same budget rules. It reads the (B, T * 25, 9) node features as a (B, 9, T, 25)
tensor and answers like the graph network does: a list of per-step logits, here one step. Its
model file is the same `.npz` + `.json` pair with `"arch": "stgcn"` in the header; it runs on the
torch backend only (`avar evaluate vision`); vision_node refuses it at start (the node's open-set
head and enrolment need the graph network's embeddings, and its lean path is numpy).
"""
import copy
from collections import deque
from typing import Dict, List, Mapping, Optional

import numpy as np
import torch
from torch import nn

from avar_ros.core.skeleton.body25 import BODY_25, NUM_JOINTS
from avar_ros.core.vision.config import option_check
from avar_ros.core.vision.graph import NUM_NODE_FEATURES

NAME = 'stgcn'
# The usual size: 10 blocks, 64 (x4), 128 (x3), 256 (x3) channels, temporal stride 2 at blocks 5
# and 8, temporal kernel 9, dropout 0.5 (Yan et al. 2018, section 4.2).
DEFAULT_CONFIG = {'name': NAME, 'channels': [64, 64, 64, 64, 128, 128, 128, 256, 256, 256],
                  'strides': [1, 1, 1, 1, 2, 1, 1, 2, 1, 1], 'temporal_kernel': 9,
                  'dropout': 0.5}


def stgcn_config(overrides: Optional[Mapping] = None) -> dict:
    """Return the validated ST-GCN configuration with `overrides` merged in."""
    config = copy.deepcopy(DEFAULT_CONFIG)
    config.update(copy.deepcopy(dict(overrides or {})))
    validate_stgcn_config(config)
    return config


def validate_stgcn_config(config: Mapping) -> None:
    """Check an ST-GCN configuration.

    Raises:
        ValueError: naming the bad key and value and what is allowed.
    """
    need = option_check(config)

    def integers(value) -> bool:
        return (isinstance(value, list) and len(value) > 0
                and all(isinstance(v, int) and not isinstance(v, bool) for v in value))

    need(config.get('name') == NAME, 'name', f'must be {NAME!r}')
    channels, strides = config.get('channels'), config.get('strides')
    need(integers(channels) and min(channels) >= 1, 'channels',
         'must be a non-empty list of integers >= 1')
    need(integers(strides) and len(strides) == len(channels) and set(strides) <= {1, 2},
         'strides', 'must be a list of 1 or 2, one per block')
    kernel = config.get('temporal_kernel')
    need(isinstance(kernel, int) and kernel >= 1 and kernel % 2 == 1, 'temporal_kernel',
         'must be an odd integer >= 1')
    dropout = config.get('dropout')
    need(isinstance(dropout, (int, float)) and 0.0 <= dropout < 1.0, 'dropout',
         'must lie in [0, 1)')


def spatial_adjacency() -> np.ndarray:
    """BODY_25 adjacency in ST-GCN's 'spatial' partitioning: (3, 25, 25), column-normalised.

    Subsets: the joint itself, neighbours nearer the centre (Neck), neighbours farther away
    (Yan et al. 2018, section 3.2).
    """
    neighbours = {j: set() for j in range(NUM_JOINTS)}
    for a, b in BODY_25.bones:
        neighbours[a].add(b)
        neighbours[b].add(a)
    hops, queue = {BODY_25.centre[0]: 0}, deque([BODY_25.centre[0]])
    while queue:
        j = queue.popleft()
        for k in neighbours[j]:
            if k not in hops:
                hops[k] = hops[j] + 1
                queue.append(k)
    adjacency = np.zeros((3, NUM_JOINTS, NUM_JOINTS), np.float32)
    for j in range(NUM_JOINTS):
        adjacency[0, j, j] = 1.0
        for k in neighbours[j]:
            adjacency[1 if hops[k] < hops[j] else 2, k, j] = 1.0
    degree = adjacency.sum((0, 1))
    return adjacency / degree[None, None, :]


class _STGCNBlock(nn.Module):
    def __init__(self, c_in: int, c_out: int, adjacency: torch.Tensor, stride: int,
                 residual: bool, kernel: int, dropout: float):
        super().__init__()
        # The adjacency is derived from BODY_25, not learnt: kept out of the model file.
        self.register_buffer('adjacency', adjacency, persistent=False)
        self.importance = nn.Parameter(torch.ones_like(adjacency))
        self.gcn = nn.Conv2d(c_in, c_out * len(adjacency), 1)
        self.tcn = nn.Sequential(nn.BatchNorm2d(c_out), nn.ReLU(), nn.Conv2d(
            c_out, c_out, (kernel, 1), (stride, 1), (kernel // 2, 0)), nn.BatchNorm2d(c_out),
            nn.Dropout(dropout))
        if not residual:
            self.residual = None
        elif c_in == c_out and stride == 1:
            self.residual = nn.Identity()
        else:
            self.residual = nn.Sequential(nn.Conv2d(c_in, c_out, 1, (stride, 1)),
                                          nn.BatchNorm2d(c_out))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        res = 0 if self.residual is None else self.residual(x)
        n, _, t, v = x.shape
        x = self.gcn(x).view(n, len(self.adjacency), -1, t, v)
        x = torch.einsum('nkctv,kvw->nctw', x, self.adjacency * self.importance)
        return torch.relu(self.tcn(x) + res)


class STGCN(nn.Module):
    """ST-GCN over the BODY_25 graph: input (N, C, T, 25), output (N, num_classes) logits.

    Blocks as in `config` (the first without residual, as the original); global average pooling
    and a 1x1 convolution to the logits.
    """

    def __init__(self, num_classes: int, in_channels: int = NUM_NODE_FEATURES,
                 config: Optional[Mapping] = None):
        """Build the network (`config` defaults to the usual size, `DEFAULT_CONFIG`)."""
        super().__init__()
        config = stgcn_config(config)
        adjacency = torch.from_numpy(spatial_adjacency())
        self.data_bn = nn.BatchNorm1d(in_channels * NUM_JOINTS)
        widths = [in_channels] + list(config['channels'])
        self.blocks = nn.ModuleList(
            _STGCNBlock(widths[i], widths[i + 1], adjacency, stride, i > 0,
                        config['temporal_kernel'], config['dropout'])
            for i, stride in enumerate(config['strides']))
        self.fc = nn.Conv2d(widths[-1], num_classes, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (N, C, T, V) to (N, num_classes) logits."""
        n, c, t, v = x.shape
        x = self.data_bn(x.permute(0, 3, 1, 2).reshape(n, v * c, t))
        x = x.reshape(n, v, c, t).permute(0, 2, 3, 1)
        for block in self.blocks:
            x = block(x)
        return self.fc(x.mean((2, 3), keepdim=True)).flatten(1)


class STGCNOnNodes(nn.Module):
    """ST-GCN called like the graph network: (nodes (B, T * 25, 9), globals) -> [logits]."""

    def __init__(self, config: Mapping, num_classes: int):
        """Build the ST-GCN of `config` over the 9 node features."""
        super().__init__()
        self.stgcn = STGCN(num_classes, NUM_NODE_FEATURES, config)

    def forward(self, nodes: torch.Tensor, globals_: torch.Tensor) -> List[torch.Tensor]:
        """Return a one-element list (one 'step') of (B, num_classes) logits; globals unused."""
        b, n, c = nodes.shape
        x = nodes.reshape(b, n // NUM_JOINTS, NUM_JOINTS, c).permute(0, 3, 1, 2)
        return [self.stgcn(x)]


def build_stgcn(config: Mapping, num_classes: int) -> STGCNOnNodes:
    """Return the trainable ST-GCN of a configuration (see `stgcn_config`)."""
    return STGCNOnNodes(config, num_classes)


def parameter_shapes(config: Mapping, num_classes: int) -> Dict[str, tuple]:
    """Return every array name -> shape of an ST-GCN model file (BatchNorm statistics too)."""
    state = build_stgcn(config, num_classes).state_dict()
    return {k: tuple(v.shape) for k, v in state.items() if not k.endswith('num_batches_tracked')}


class TorchSTGCN:
    """Eval-mode ST-GCN of a model file, called like `NumpyGraphNetwork` (logits per step)."""

    def __init__(self, model):
        """Build the network of a `VisionModel` with arch 'stgcn' and load its weights."""
        from avar_ros.core.vision.torch_backend import load_arrays
        torch.set_num_threads(1)
        self.network = build_stgcn(model.config, len(model.classes))
        load_arrays(self.network, model.weights)
        self.network.eval()

    def __call__(self, nodes: np.ndarray, globals_: np.ndarray) -> List[np.ndarray]:
        """Return [(B, C) logits] of (B, T * 25, 9) normalised node features."""
        with torch.no_grad():
            outputs = self.network(torch.from_numpy(np.array(nodes, np.float32)), None)
        return [o.numpy() for o in outputs]
