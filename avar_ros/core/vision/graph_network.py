"""Encode-process-decode graph network (torch), in the style of DeepMind's graph_nets.

Encoder: independent maps of node features (9 -> d, the encoder block) and globals (C -> d, linear:
the input globals are zeros, so this is a learned constant); edges are not encoded.
Core, applied `steps` times with shared weights to concat(encoder output, previous core output):
a message from each edge's sender state and edge type, aggregated per receiver ('avg' | 'sum');
nodes update from (own state, aggregate, global); the global from (aggregated nodes, global).
Decoder after every step: global -> num_classes logits.

Messages depend only on (sender, edge type) and there are two edge types, so the message function
runs once per (node, type) pair, 2N rows instead of E, and edges gather from that table: the same
function, fewer evaluations.
"""
from typing import Callable, Dict, List, Mapping

import torch
from torch import nn

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.blocks import block_factory
from avar_ros.core.vision.config import AGGREGATIONS, block_sizes
from avar_ros.core.vision.graph import NUM_EDGE_TYPES, topology

BlockFactory = Callable[[int, int], nn.Module]


class EncodeProcessDecode(nn.Module):
    """The graph network; each function is built from a factory (size_in, size_out) -> Module."""

    def __init__(self, num_classes: int, latent: int, steps: int, aggregation: str,
                 encoder_fn: BlockFactory, core_fn: BlockFactory, decoder_fn: BlockFactory):
        """Build the six functions of `config.block_sizes`.

        Raises:
            ValueError: unknown aggregation or steps < 1.
        """
        super().__init__()
        if aggregation not in AGGREGATIONS:
            raise ValueError(f'aggregation must be one of {list(AGGREGATIONS)}, '
                             f'got {aggregation!r}')
        if steps < 1:
            raise ValueError(f'steps (message-passing steps) must be >= 1, got {steps}')
        self.num_classes, self.latent, self.steps = num_classes, latent, steps
        self.aggregation = aggregation
        factories = {'encoder': encoder_fn, 'core': core_fn, 'decoder': decoder_fn,
                     'linear': nn.Linear}
        for name, (role, size_in, size_out) in block_sizes(latent, num_classes).items():
            setattr(self, name, factories[role](size_in, size_out))
        self._topologies: Dict[int, dict] = {}

    def _topology(self, num_nodes: int) -> dict:
        if num_nodes not in self._topologies:
            topo = topology(num_nodes // NUM_JOINTS)
            self._topologies[num_nodes] = {
                'table_index': torch.from_numpy(topo.message_index.copy()),
                'receivers': torch.from_numpy(topo.receivers.copy()),
                'in_degree': torch.from_numpy(topo.in_degree.copy())[None, :, None]}
        return self._topologies[num_nodes]

    def _aggregate_nodes(self, nodes: torch.Tensor) -> torch.Tensor:
        return nodes.mean(1) if self.aggregation == 'avg' else nodes.sum(1)

    def _core(self, nodes: torch.Tensor, globals_: torch.Tensor, topo: dict):
        batch, num_nodes, width = nodes.shape
        types = torch.eye(NUM_EDGE_TYPES, dtype=nodes.dtype).expand(batch, num_nodes, -1, -1)
        table = torch.cat([nodes[:, :, None].expand(-1, -1, NUM_EDGE_TYPES, -1), types], -1)
        table = self.core_edge(table.reshape(-1, width + NUM_EDGE_TYPES))
        table = table.reshape(batch, num_nodes * NUM_EDGE_TYPES, -1)
        messages = table[:, topo['table_index']]
        aggregate = torch.zeros(batch, num_nodes, messages.shape[-1], dtype=nodes.dtype)
        aggregate = aggregate.index_add(1, topo['receivers'], messages)
        if self.aggregation == 'avg':
            aggregate = aggregate / topo['in_degree']
        node_in = torch.cat([nodes, aggregate, globals_[:, None].expand(-1, num_nodes, -1)], -1)
        nodes = self.core_node(node_in.reshape(batch * num_nodes, -1)).reshape(
            batch, num_nodes, -1)
        globals_ = self.core_global(torch.cat([self._aggregate_nodes(nodes), globals_], -1))
        return nodes, globals_

    def forward(self, nodes: torch.Tensor, globals_: torch.Tensor) -> List[torch.Tensor]:
        """Run the network.

        Args:
            nodes: (B, N, 9) normalised node features, N = 25 * n_frames.
            globals_: (B, num_classes) input globals (zeros).

        Returns:
            `steps` tensors (B, num_classes): the decoded logits after each step (answer = last).
        """
        return [self.decoder(z) for z in self.latent_globals(nodes, globals_)]

    def latent_globals(self, nodes: torch.Tensor, globals_: torch.Tensor) -> List[torch.Tensor]:
        """Return the (B, d) latent global after each message-passing step (decoder inputs)."""
        batch, num_nodes, _ = nodes.shape
        topo = self._topology(num_nodes)
        encoded_nodes = self.encoder_node(nodes.reshape(batch * num_nodes, -1)).reshape(
            batch, num_nodes, -1)
        encoded_globals = self.encoder_global(globals_)
        latent_nodes, latent_globals = encoded_nodes, encoded_globals
        outputs = []
        for _ in range(self.steps):
            latent_nodes, latent_globals = self._core(
                torch.cat([encoded_nodes, latent_nodes], -1),
                torch.cat([encoded_globals, latent_globals], -1), topo)
            outputs.append(latent_globals)
        return outputs


def build_network(config: Mapping, num_classes: int) -> EncodeProcessDecode:
    """Return the network of a resolved configuration (see `config.resolve_config`)."""
    return EncodeProcessDecode(
        num_classes, config['latent'], config['steps'], config['aggregation'],
        encoder_fn=block_factory(config['encoder'], config),
        core_fn=block_factory(config['core'], config),
        decoder_fn=block_factory(config['decoder'], config))
