"""Does the window reach the output? A check of conf1..conf4 at initialisation, before training.

For 16 windows of random node features, the std across windows of each block's output divided
by its mean |value|, per block and message-passing step. Near 0 the block answers (almost) the
same for every window. Before the TabCNN's skip map, conf3's latent global gave 0.04-0.05 (it sat
at chance for 7 epochs) and conf4's 0.03 (it never left chance in 20 epochs); with it 0.26 / 0.21
and 0.21 / 0.20 (steps 1 / 2), conf1 0.29 / 0.38 (docs/vision.md "Configurations").

    python docs/vision_search/window_reach_probe.py [conf1,conf3,conf4]
"""
import sys

import torch

from avar_ros.core.vision.config import resolve_config
from avar_ros.core.vision.graph_network import build_network

BLOCKS = ('encoder_node', 'core_edge', 'core_node', 'core_global', 'decoder')


def reach(conf: str, windows: int = 16, seed: int = 0) -> dict:
    """Return block/step -> std across windows / mean |value| of the block's output."""
    torch.manual_seed(seed)
    network = build_network(resolve_config(conf), 7).eval()
    outputs = {name: [] for name in BLOCKS}
    for name in BLOCKS:
        getattr(network, name).register_forward_hook(
            lambda module, inputs, out, name=name: outputs[name].append(out.detach()))
    with torch.no_grad():
        network(torch.randn(windows, 250, 9), torch.zeros(windows, 7))
    ratios = {}
    for name, steps in outputs.items():
        for step, out in enumerate(steps):
            out = out.reshape(windows, -1, out.shape[-1])
            ratios[f'{name}[{step}]'] = float(out.std(0).mean() / out.abs().mean())
    return ratios


if __name__ == '__main__':
    torch.set_num_threads(1)
    for conf in (sys.argv[1] if len(sys.argv) > 1 else 'conf1,conf3,conf4').split(','):
        print(conf, ' '.join(f'{k} {v:.3f}' for k, v in reach(conf).items()))
