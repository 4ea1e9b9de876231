"""The two block types of the graph network (torch): NMLP and TabCNN (SPEC 3 "Graph network").

Both map (M, size_in) -> (M, size_out). Weight names match `config.block_parameter_shapes`.
"""
from typing import Callable, Mapping

import torch
from torch import nn

from avar_ros.core.vision.numpy_model import conv_unroll_index


class _Layer(nn.Module):
    """Linear -> BatchNorm -> ReLU -> dropout."""

    def __init__(self, size_in: int, size_out: int, dropout: float):
        super().__init__()
        self.linear = nn.Linear(size_in, size_out)
        self.norm = nn.BatchNorm1d(size_out)
        self.dropout = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.dropout(torch.relu(self.norm(self.linear(x))))


class NMLP(nn.Module):
    """Stacked (Linear, BatchNorm, ReLU, dropout) layers and a linear output layer."""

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


class UnrolledConv(nn.Module):
    """3x3 'same' convolution of flattened channels-last images as one dense matrix product.

    The images are tiny (side x side, side 4..8), where Conv2d is dominated by per-call overhead;
    the kernel is the same (c_out, c_in, 3, 3) parameter, scattered into the unrolled matrix of
    `numpy_model.conv_unroll_index` at every call, so gradients flow to the kernel.
    """

    def __init__(self, c_in: int, c_out: int, side: int):
        """Create kernel and bias initialised as torch's Conv2d."""
        super().__init__()
        reference = nn.Conv2d(c_in, c_out, 3, padding=1)
        self.weight = nn.Parameter(reference.weight.detach().clone())
        self.bias = nn.Parameter(reference.bias.detach().clone())
        self.side, self.c_in, self.c_out = side, c_in, c_out
        for name, index in zip(('rows', 'cols', 'taps'), conv_unroll_index(side, c_in, c_out)):
            self.register_buffer(name, torch.from_numpy(index), persistent=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (M, side * side * c_in) to (M, side * side * c_out)."""
        matrix = torch.zeros(self.side ** 2 * self.c_in, self.side ** 2 * self.c_out,
                             dtype=x.dtype)
        matrix = matrix.index_put((self.rows, self.cols), self.weight.flatten()[self.taps])
        return x @ matrix + self.bias.repeat(self.side ** 2)


class _ConvLayer(nn.Module):
    """Conv 3x3 -> BatchNorm over channels -> ReLU -> dropout -> optional 2x2 max-pool."""

    def __init__(self, c_in: int, c_out: int, side: int, dropout: float, pool: bool):
        super().__init__()
        self.conv = UnrolledConv(c_in, c_out, side)
        self.norm = nn.BatchNorm1d(c_out)
        self.dropout = nn.Dropout(dropout)
        self.side, self.c_out, self.pool = side, c_out, pool

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        m = len(x)
        x = self.norm(self.conv(x).reshape(-1, self.c_out)).reshape(m, -1)
        x = self.dropout(torch.relu(x))
        if self.pool:
            half = self.side // 2
            x = x.reshape(m, half, 2, half, 2, self.c_out).amax(dim=(2, 4)).reshape(m, -1)
        return x


class TabCNN(nn.Module):
    """Dense up to a side x side matrix, 3 convolutions (the last two pooled), dense down.

    Expand (Linear, ReLU) -> image (side, side, 1) -> conv, conv + pool, conv + pool ->
    flatten (y, x, c) -> Linear `hidden`, ReLU, dropout -> Linear to size_out.
    """

    def __init__(self, size_in: int, size_out: int, side: int = 4, channels: int = 8,
                 hidden: int = 32, dropout: float = 0.0):
        """Build the block; `side` must be a multiple of 4."""
        super().__init__()
        self.expand = nn.Linear(size_in, side * side)
        self.convs = nn.ModuleList([_ConvLayer(1, channels, side, dropout, False),
                                    _ConvLayer(channels, channels, side, dropout, True),
                                    _ConvLayer(channels, channels, side // 2, dropout, True)])
        self.hidden = nn.Linear(channels * (side // 4) ** 2, hidden)
        self.dropout = nn.Dropout(dropout)
        self.out = nn.Linear(hidden, size_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (M, size_in) to (M, size_out)."""
        x = torch.relu(self.expand(x))
        for conv in self.convs:
            x = conv(x)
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
