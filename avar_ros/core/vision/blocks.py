"""The two block types of the graph network (torch): NMLP and TabCNN (SPEC 3 "Graph network").

Both map (M, size_in) -> (M, size_out). Weight names match `config.block_parameter_shapes`.
"""
from typing import Callable, Mapping

import torch
from torch import nn


class _Layer(nn.Module):
    """Linear -> LayerNorm -> ReLU -> dropout.

    LayerNorm normalises each row by its own statistics: the same in training and eval mode and
    at every message-passing step (BatchNorm's running statistics mixed the steps' distributions).
    """

    def __init__(self, size_in: int, size_out: int, dropout: float):
        super().__init__()
        self.linear = nn.Linear(size_in, size_out)
        self.norm = nn.LayerNorm(size_out)
        self.dropout = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.dropout(torch.relu(self.norm(self.linear(x))))


class NMLP(nn.Module):
    """Stacked (Linear, LayerNorm, ReLU, dropout) layers and a linear output layer."""

    def __init__(self, size_in: int, size_out: int, hidden: int = 64, layers: int = 1,
                 dropout: float = 0.0):
        """Build `layers` hidden layers of width `hidden`."""
        super().__init__()
        widths = [size_in] + [hidden] * layers
        self.layers = nn.ModuleList(_Layer(a, b, dropout) for a, b in zip(widths, widths[1:]))
        self.out = nn.Linear(widths[-1], size_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (M, size_in) to (M, size_out)."""
        for layer in self.layers:
            x = layer(x)
        return self.out(x)


class _ConvLayer(nn.Module):
    """Conv 3x3 -> GroupNorm(1 group) -> ReLU -> dropout -> optional 2x2 max-pool, NCHW."""

    def __init__(self, c_in: int, c_out: int, dropout: float, pool: bool):
        super().__init__()
        self.conv = nn.Conv2d(c_in, c_out, 3, padding=1)
        self.norm = nn.GroupNorm(1, c_out)  # per-sample statistics over (c, y, x)
        self.dropout = nn.Dropout(dropout)
        self.pool = pool

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.dropout(torch.relu(self.norm(self.conv(x))))
        return nn.functional.max_pool2d(x, 2) if self.pool else x


class TabCNN(nn.Module):
    """Dense up to a side x side matrix, 3 convolutions (the last two pooled), dense down.

    Expand (Linear, ReLU) -> image (1, side, side) -> conv, conv + pool, conv + pool ->
    flatten channels-last (y, x, c) -> Linear `hidden`, ReLU, dropout -> Linear to size_out.
    """

    def __init__(self, size_in: int, size_out: int, side: int = 8, channels: int = 8,
                 hidden: int = 64, dropout: float = 0.0):
        """Build the block; `side` must be a multiple of 4."""
        super().__init__()
        self.side = side
        self.expand = nn.Linear(size_in, side * side)
        self.convs = nn.ModuleList([_ConvLayer(1, channels, dropout, False),
                                    _ConvLayer(channels, channels, dropout, True),
                                    _ConvLayer(channels, channels, dropout, True)])
        self.hidden = nn.Linear(channels * (side // 4) ** 2, hidden)
        self.dropout = nn.Dropout(dropout)
        self.out = nn.Linear(hidden, size_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (M, size_in) to (M, size_out)."""
        x = torch.relu(self.expand(x)).reshape(-1, 1, self.side, self.side)
        for conv in self.convs:
            x = conv(x)
        x = x.permute(0, 2, 3, 1).flatten(1)
        return self.out(self.dropout(torch.relu(self.hidden(x))))


def block_factory(kind: str, config: Mapping) -> Callable[[int, int], nn.Module]:
    """Return a factory (size_in, size_out) -> new block of type `kind` with `config`'s options.

    Raises:
        ValueError: unknown block type.
    """
    if kind == 'nmlp':
        options = config['nmlp']
        return lambda size_in, size_out: NMLP(size_in, size_out, **options)
    if kind == 'tabcnn':
        options = config['tabcnn']
        return lambda size_in, size_out: TabCNN(size_in, size_out, **options)
    raise ValueError(f'unknown block type {kind!r}; known: nmlp, tabcnn')
