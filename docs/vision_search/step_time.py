"""Seconds per training step (batch 32, one thread) of conf1..conf4 on random windows.

Forward, loss over the steps, backward and an Adam step, as `train.Trainer.fit` does; median of
5 steps after 2 warm-up steps. docs/vision.md "Configurations" quotes it (conf3 0.66 s, conf1
0.10 s in one run at load ~3.5).

    python docs/vision_search/step_time.py [conf1,conf3]
"""
import sys
import time

import torch

from avar_ros.core.vision.config import resolve_config
from avar_ros.core.vision.graph_network import build_network


def step_seconds(conf: str, steps: int = 5, seed: int = 0) -> float:
    """Return the median seconds of one training step of `conf` (7 classes, 10-step windows)."""
    torch.manual_seed(seed)
    network = build_network(resolve_config(conf), 7).train()
    optimiser = torch.optim.Adam(network.parameters(), 1e-3)
    x, y = torch.randn(32, 250, 9), torch.randint(0, 7, (32,))
    times = []
    for k in range(steps + 2):
        start = time.perf_counter()
        outputs = network(x, torch.zeros(32, 7))
        loss = sum(torch.nn.functional.cross_entropy(o, y) for o in outputs)
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        if k >= 2:
            times.append(time.perf_counter() - start)
    return sorted(times)[len(times) // 2]


if __name__ == '__main__':
    torch.set_num_threads(1)
    for conf in (sys.argv[1] if len(sys.argv) > 1 else 'conf1,conf3,conf4').split(','):
        print(f'{conf} {step_seconds(conf):.3f} s per training step')
