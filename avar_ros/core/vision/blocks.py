"""The two block types of the graph network (torch): NMLP and TabCNN (SPEC 3 "Graph network").

Both map (M, size_in) -> (M, size_out). Weight names match `config.block_parameter_shapes`.
"""
import math
from typing import Callable, Mapping

import torch
from torch import nn

from avar_ros.core.vision.numpy_model import conv_unroll_index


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


class _Conv3x3(nn.Module):
    """3x3 'same' convolution of flattened channels-last (y, x, c) images: one matrix product.

    The kernel is unrolled into its dense (side^2 c_in, side^2 c_out) matrix
    (`numpy_model.conv_unroll_index`, the numpy path's matrix), so the tiny images of a TabCNN run
    as one product per layer; torch's Conv2d backward on 8 x 8 images was most of a training step.
    """

    def __init__(self, c_in: int, c_out: int, side: int):
        super().__init__()
        self.weight = nn.Parameter(torch.empty(c_out, c_in, 3, 3))
        self.bias = nn.Parameter(torch.empty(c_out))
        nn.init.kaiming_normal_(self.weight, nonlinearity='relu')  # He: a ReLU follows
        nn.init.uniform_(self.bias, -1 / math.sqrt(9 * c_in), 1 / math.sqrt(9 * c_in))
        rows, cols, taps = conv_unroll_index(side, c_in, c_out)
        for name, index in (('rows', rows), ('cols', cols), ('taps', taps)):
            self.register_buffer(name, torch.from_numpy(index), persistent=False)
        self.shape = (side * side * c_in, side * side * c_out)
        self.cells = side * side

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        matrix = x.new_zeros(self.shape).index_put((self.rows, self.cols),
                                                   self.weight.flatten()[self.taps])
        return torch.addmm(self.bias.repeat(self.cells), x, matrix)


class _ConvLayer(nn.Module):
    """Conv 3x3 -> optional 2x2 max-pool -> GroupNorm(1 group) -> ReLU -> dropout (y, x, c).

    Pooling before the normalisation (ReLU and max-pool commute) puts the normalisation, the ReLU
    and the dropout on the pooled map, a quarter of the values: most of a step was these
    element-wise passes over the 8 x 8 x c map, not the products.
    """

    def __init__(self, c_in: int, c_out: int, side: int, dropout: float, pool: bool):
        super().__init__()
        self.conv = _Conv3x3(c_in, c_out, side)
        self.norm = nn.GroupNorm(1, c_out)  # its affine parameters; statistics per sample
        self.dropout = nn.Dropout(dropout) if dropout > 0 else nn.Identity()
        self.side, self.channels, self.pool = side, c_out, pool

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.conv(x)
        side = self.side
        if self.pool:  # a channels-last view, so max_pool2d runs its channels-last kernel
            image = x.reshape(-1, side, side, self.channels).permute(0, 3, 1, 2)
            x = nn.functional.max_pool2d(image, 2).permute(0, 2, 3, 1).reshape(len(x), -1)
            side //= 2
        cells = side * side
        x = torch.relu(nn.functional.layer_norm(  # one group: the statistics of the whole row
            x, x.shape[-1:], self.norm.weight.repeat(cells), self.norm.bias.repeat(cells),
            self.norm.eps))
        return self.dropout(x)


class TabCNN(nn.Module):
    """Dense up to a side x side matrix, 3 convolutions (the first two pooled), dense down, + skip.

    Expand (Linear, ReLU) -> image (side, side, 1) -> conv + pool, conv + pool, conv (at side/4)
    -> flattened channels-last (y, x, c) -> Linear `hidden`, ReLU, dropout -> Linear to size_out,
    plus a linear map of the input (`skip`, ResNet's projection shortcut): the block never passes
    less of its input than a linear map, so a stack of them (conf3: message -> node -> global;
    conf4: encoder to decoder) carries the window to the output from the first step (without it
    conf3 sat at chance for 7 epochs and conf4 for all 20). Pooling early keeps the expansion
    (side^2) and the final map (channels * (side/4)^2) and costs a quarter of the multiply-adds
    of pooling after the second and third convolutions.
    """

    def __init__(self, size_in: int, size_out: int, side: int = 8, channels: int = 8,
                 hidden: int = 64, dropout: float = 0.0):
        """Build the block; `side` must be a multiple of 4."""
        super().__init__()
        self.expand = nn.Linear(size_in, side * side)
        self.skip = nn.Linear(size_in, size_out, bias=False)
        self.convs = nn.ModuleList([_ConvLayer(1, channels, side, dropout, True),
                                    _ConvLayer(channels, channels, side // 2, dropout, True),
                                    _ConvLayer(channels, channels, side // 4, dropout, False)])
        self.hidden = nn.Linear(channels * (side // 4) ** 2, hidden)
        self.dropout = nn.Dropout(dropout) if dropout > 0 else nn.Identity()
        self.out = nn.Linear(hidden, size_out)
        for layer in (self.expand, self.hidden):
            nn.init.kaiming_normal_(layer.weight, nonlinearity='relu')

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (M, size_in) to (M, size_out)."""
        image = torch.relu(self.expand(x))
        for conv in self.convs:
            image = conv(image)
        return self.out(self.dropout(torch.relu(self.hidden(image)))) + self.skip(x)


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
