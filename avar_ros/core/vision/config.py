"""Named graph-network configurations (conf1..conf4) and the weight shapes they imply.

Torch-free, so the lean inference path and the model-file checks can use it. Configurations inherit
from a base through `_base_` (the mmaction2 pattern) and differ only in the options SPEC 3 names:

| conf | encoder | core | aggregation | decoder |
|---|---|---|---|---|
| conf1 | nmlp | nmlp | avg | nmlp |
| conf2 | nmlp | nmlp | sum | nmlp |
| conf3 | nmlp | tabcnn | avg | nmlp |
| conf4 | tabcnn | tabcnn | avg | tabcnn |
"""
import copy
from typing import Callable, Dict, Mapping, Optional, Tuple

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.graph import NUM_EDGE_TYPES, NUM_NODE_FEATURES

BLOCKS = ('nmlp', 'tabcnn')
AGGREGATIONS = ('avg', 'sum')

CONFIGS: Dict[str, dict] = {
    'base': {
        'latent': 32,            # d: width of every encoded and core state
        'steps': 2,              # message-passing steps (thesis best: 2)
        'aggregation': 'avg',
        'encoder': 'nmlp', 'core': 'nmlp', 'decoder': 'nmlp',
        'nmlp': {'hidden': 64, 'layers': 1, 'dropout': 0.0},
        # TabCNN: dense to a side x side matrix, 3 convolutions 3x3 with `channels` (the first
        # two 2x2 max-pooled), dense `hidden`, dense to the output size. Neither the side^2
        # expansion nor the channels * (side / 4)^2 pooled map may be narrower than `latent`.
        'tabcnn': {'side': 8, 'channels': 8, 'hidden': 64, 'dropout': 0.05},
    },
    'conf1': {'_base_': 'base'},
    'conf2': {'_base_': 'conf1', 'aggregation': 'sum'},
    'conf3': {'_base_': 'conf1', 'core': 'tabcnn', 'tabcnn': {'dropout': 0.0}},
    'conf4': {'_base_': 'conf3', 'encoder': 'tabcnn', 'decoder': 'tabcnn'},
}
CONFIG_NAMES = ('conf1', 'conf2', 'conf3', 'conf4')


def _merge(base: dict, update: Mapping) -> dict:
    out = copy.deepcopy(base)
    for key, value in update.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def resolve_config(name: str, overrides: Optional[Mapping] = None) -> dict:
    """Return the full, validated configuration `name` with `overrides` merged in.

    Raises:
        ValueError: unknown name or an invalid value (the message names it).
    """
    if name not in CONFIGS:
        raise ValueError(f'unknown configuration {name!r}; known: {list(CONFIG_NAMES)}')
    chain, current = [], name
    while current is not None:
        entry = CONFIGS[current]
        chain.append(entry)
        current = entry.get('_base_')
    config: dict = {}
    for entry in reversed(chain):
        config = _merge(config, {k: v for k, v in entry.items() if k != '_base_'})
    config = _merge(config, overrides or {})
    config['name'] = name
    validate_config(config)
    return config


def option_check(config: Mapping) -> Callable[[bool, str, str], None]:
    """Return need(ok, key, allowed), which raises a ValueError naming the option unless ok.

    The message names the configuration, the key (dotted for a nested option: "tabcnn.side"),
    its value and what is allowed.
    """
    def need(ok: bool, key: str, allowed: str) -> None:
        if not ok:
            value = config
            for part in key.split('.'):
                value = value.get(part) if isinstance(value, Mapping) else None
            raise ValueError(f'configuration {config.get("name", "?")!r}: {key}={value!r} '
                             f'is invalid, {allowed}')
    return need


def validate_config(config: Mapping) -> None:
    """Check every option of a resolved configuration.

    Raises:
        ValueError: naming the bad key and value and what is allowed.
    """
    need = option_check(config)
    for key in ('encoder', 'core', 'decoder'):
        need(config.get(key) in BLOCKS, key, f'must be one of {list(BLOCKS)}')
    need(config.get('aggregation') in AGGREGATIONS, 'aggregation',
         f'must be one of {list(AGGREGATIONS)}')
    for key in ('latent', 'steps', 'nmlp.hidden', 'nmlp.layers', 'tabcnn.channels',
                'tabcnn.hidden'):
        section, _, field = key.rpartition('.')
        value = (config.get(section) or {}).get(field) if section else config.get(field)
        need(isinstance(value, int) and not isinstance(value, bool) and value >= 1, key,
             'must be an integer >= 1')
    side = (config.get('tabcnn') or {}).get('side')
    need(isinstance(side, int) and side >= 4 and side % 4 == 0, 'tabcnn.side',
         'must be a multiple of 4 (two 2x2 poolings)')
    tab, latent = config['tabcnn'], config['latent']
    need(side ** 2 >= latent and tab['channels'] * (side // 4) ** 2 >= latent, 'tabcnn.side',
         f'with tabcnn.channels={tab["channels"]} gives an expansion (side^2) or pooled map '
         f'(channels * (side/4)^2) narrower than latent={latent}: a bottleneck, not a TabCNN')
    for key in ('nmlp', 'tabcnn'):
        dropout = config[key].get('dropout')
        need(isinstance(dropout, (int, float)) and 0.0 <= dropout < 1.0, f'{key}.dropout',
             'must lie in [0, 1)')


def block_sizes(latent: int, num_classes: int) -> Dict[str, Tuple[str, int, int]]:
    """Return every function of the network as name -> (role, input size, output size).

    The role ('encoder' | 'core' | 'decoder') selects the block type in a configuration; role
    'linear' is a plain linear map: the global encoder, whose input is always zeros, so it is a
    learned constant. The core
    sees concat(encoder output, previous core output), so its states have 2d entries; a message
    sees (sender state, edge type); a node update (own state, aggregate, global); the global
    update (nodes aggregated over time per joint, 25 x d, and the global): nodes carry no joint
    identity, and one mean over all 25 x T nodes drowned the two moving wrists in the still
    joints (the network barely learnt).
    """
    d = latent
    return {
        'encoder_node': ('encoder', NUM_NODE_FEATURES, d),
        'encoder_global': ('linear', num_classes, d),
        'core_edge': ('core', 2 * d + NUM_EDGE_TYPES, d),
        'core_node': ('core', 2 * d + d + 2 * d, d),
        'core_global': ('core', NUM_JOINTS * d + 2 * d, d),
        'decoder': ('decoder', d, num_classes),
    }


def _norm_shapes(prefix: str, size: int) -> Dict[str, tuple]:
    """Return the affine parameters of a LayerNorm / GroupNorm (no running statistics)."""
    return {f'{prefix}.{n}': (size,) for n in ('weight', 'bias')}


def block_parameter_shapes(prefix: str, kind: str, size_in: int, size_out: int,
                           config: Mapping) -> Dict[str, tuple]:
    """Return the weight names and shapes of one block (torch state_dict naming)."""
    shapes: Dict[str, tuple] = {}
    if kind == 'nmlp':
        hidden, width = config['nmlp']['hidden'], size_in
        for i in range(config['nmlp']['layers']):
            shapes[f'{prefix}.layers.{i}.linear.weight'] = (hidden, width)
            shapes[f'{prefix}.layers.{i}.linear.bias'] = (hidden,)
            shapes.update(_norm_shapes(f'{prefix}.layers.{i}.norm', hidden))
            width = hidden
    else:
        tab = config['tabcnn']
        side, channels = tab['side'], tab['channels']
        shapes[f'{prefix}.expand.weight'] = (side * side, size_in)
        shapes[f'{prefix}.expand.bias'] = (side * side,)
        shapes[f'{prefix}.skip.weight'] = (size_out, size_in)
        for k, c_in in enumerate((1, channels, channels)):
            shapes[f'{prefix}.convs.{k}.conv.weight'] = (channels, c_in, 3, 3)
            shapes[f'{prefix}.convs.{k}.conv.bias'] = (channels,)
            shapes.update(_norm_shapes(f'{prefix}.convs.{k}.norm', channels))
        shapes[f'{prefix}.hidden.weight'] = (tab['hidden'], channels * (side // 4) ** 2)
        shapes[f'{prefix}.hidden.bias'] = (tab['hidden'],)
        hidden = tab['hidden']
    shapes[f'{prefix}.out.weight'] = (size_out, hidden)
    shapes[f'{prefix}.out.bias'] = (size_out,)
    return shapes


def parameter_shapes(config: Mapping, num_classes: int) -> Dict[str, tuple]:
    """Return every weight name -> shape of the network built from `config`."""
    shapes: Dict[str, tuple] = {}
    for name, (role, size_in, size_out) in block_sizes(config['latent'], num_classes).items():
        if role == 'linear':
            shapes.update({f'{name}.weight': (size_out, size_in), f'{name}.bias': (size_out,)})
        else:
            shapes.update(block_parameter_shapes(name, config[role], size_in, size_out, config))
    return shapes
