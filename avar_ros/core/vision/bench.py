"""`avar bench vision`: per-window latency of conf1..conf4 (numpy, torch) against an ST-GCN.

The ST-GCN (stgcn.py, the usual size) reads the same 9 node features as the graph network.

Everything runs on one thread (torch.set_num_threads(1), BLAS limited to 1) at batch 1 on the same
windows: SYNTHETIC clips refined and windowed as in training. conf1..conf4 other than the model
file's own configuration get random weights (latency does not depend on the values).
"""
from typing import Dict, List

import numpy as np
import torch
from torch import nn

from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.vision.classifier import VisionClassifier, window_features
from avar_ros.core.vision.config import CONFIG_NAMES, resolve_config
from avar_ros.core.vision.graph import NUM_NODE_FEATURES
from avar_ros.core.vision.comparison import timed_ms
from avar_ros.core.vision.graph_network import build_network
from avar_ros.core.vision.model_file import load_model, VisionModel
from avar_ros.core.vision.numpy_model import NumpyGraphNetwork
from avar_ros.core.vision.stgcn import STGCN
from avar_ros.core.vision.torch_backend import network_arrays


def _flops(module: nn.Module, *inputs) -> int:
    from torch.utils.flop_counter import FlopCounterMode
    with FlopCounterMode(display=False) as counter, torch.no_grad():
        module(*inputs)
    return int(counter.get_total_flops())


def peak_gflops(size: int = 2048, repeats: int = 5) -> Dict[str, float]:
    """Per-core fp32 peak estimate: the best of `repeats` size^3 matmuls on one thread."""
    a = np.random.default_rng(0).standard_normal((size, size)).astype(np.float32)
    ta = torch.from_numpy(a)
    out = {}
    for name, fn in (('torch', lambda: ta @ ta), ('numpy', lambda: a @ a)):
        fn()
        best = min(timed_ms(lambda _: fn(), [None] * repeats, warmup=1))
        out[name] = 2 * size ** 3 / (best * 1e-3) / 1e9
    return out


def bench_windows(model: VisionModel, count: int, seed: int = 0) -> List[tuple]:
    """Return `count` (stamps, joints) windows cut from SYNTHETIC clips as the node cuts them."""
    from avar_ros.core.data.synthetic import generate_clip
    from avar_ros.core.pose.refiner import PoseRefiner
    from avar_ros.core.vision.window import SlidingWindows
    windows, k = [], 0
    while len(windows) < count:
        clip = generate_clip(model.classes[k % len(model.classes)], seed=seed + k, duration=6.0)
        stamps, joints = PoseRefiner().refine_sequence(clip)
        cutter = SlidingWindows(model.window_duration, 0.5)
        windows += [(w.seconds, w.joints) for w in cutter.windows(stamps, joints)
                    if w.skip_reason is None]
        k += 1
    return windows[:count]


def run_benchmark(model_path: str, count: int = 300, memory=None) -> str:
    """Run every measurement and return the README table (markdown).

    Args:
        model_path: the model file whose configuration, windows and training time are used.
        count: timed windows per network.
        memory: backend -> resident MB of a vision_node process, measured by the caller.
    """
    from threadpoolctl import threadpool_limits
    threadpool_limits(1)
    torch.set_num_threads(1)
    model = load_model(model_path)
    windows = bench_windows(model, count)
    features = window_features(model, windows)
    inputs = [features[i:i + 1] for i in range(len(features))]
    zeros = np.zeros((1, len(model.classes)), np.float32)
    peak = peak_gflops()
    rows = []
    for conf in CONFIG_NAMES:
        if conf == model.config['name']:
            config = model.config
            weights = model.weights
        else:
            config = resolve_config(conf, {'steps': model.config['steps']})
            torch.manual_seed(0)
            weights = network_arrays(build_network(config, len(model.classes)).eval())
        network = build_network(config, len(model.classes))
        network.load_state_dict({k: torch.from_numpy(v) for k, v in weights.items()},
                                strict=False)
        network.eval()
        numpy_net = NumpyGraphNetwork(config, len(model.classes), weights)
        flops = _flops(network, torch.from_numpy(inputs[0]), torch.from_numpy(zeros))
        params = sum(p.numel() for p in network.parameters())
        t_numpy = timed_ms(lambda x: numpy_net(x, zeros), inputs)
        with torch.no_grad():
            t_torch = timed_ms(lambda x: network(torch.from_numpy(x), torch.from_numpy(zeros)),
                               inputs)
        rows.append((f'{conf} numpy', params, flops, t_numpy, peak['numpy']))
        rows.append((f'{conf} torch', params, flops, t_torch, peak['torch']))
    classifier = VisionClassifier(model)
    t_total = timed_ms(lambda w: classifier.probabilities([w]), windows)
    for frames in (model.n_frames, int(round(model.window_duration * 30))):
        baseline = STGCN(len(model.classes)).eval()   # as `avar train vision --arch stgcn`
        x = torch.randn(1, NUM_NODE_FEATURES, frames, NUM_JOINTS)
        with torch.no_grad():
            t_base = timed_ms(lambda _: baseline(x), [None] * min(count, 100))
        rows.append((f'ST-GCN, T={frames}', sum(p.numel() for p in baseline.parameters()),
                     _flops(baseline, x), t_base, peak['torch']))
    base_median = float(np.median(rows[-2][3]))
    lines = [f'One thread, batch 1, {count} SYNTHETIC windows of {model.window_duration:g} s '
             f'resampled to {model.n_frames} steps; per-core fp32 peak (2048^3 matmul, one '
             f'thread): torch {peak["torch"]:.0f} GFLOP/s, numpy {peak["numpy"]:.0f} GFLOP/s.', '',
             '| network | parameters | MFLOP/window | median ms | p99 ms | share of peak | '
             'ST-GCN (T=n_frames) / this |', '|---|---|---|---|---|---|---|']
    for name, params, flops, times, peak_rate in rows:
        median = float(np.median(times))
        lines.append(f'| {name} | {params:,} | {flops / 1e6:.1f} | {median:.3f} | '
                     f'{np.percentile(times, 99):.3f} | '
                     f'{flops / (median * 1e-3) / (peak_rate * 1e9):.1%} | '
                     f'{base_median / median:.1f}x |')
    lines += ['', f'{model.config["name"]} (the model file) window -> probabilities, numpy, '
              f'incl. resampling and features: median {np.median(t_total):.3f} ms, p99 '
              f'{np.percentile(t_total, 99):.3f} ms.']
    if memory:
        lines.append('vision_node resident memory (VmRSS after loading the model): '
                     + ', '.join(f'{k} backend {v:.0f} MB' for k, v in memory.items()) + '.')
    seconds = model.info.get('training_seconds')
    if seconds is not None:
        lines.append(f'Training time of {model_path}: {seconds:.0f} s '
                     f'({model.info.get("epochs_run")} epochs, '
                     f'{model.info.get("options", {}).get("threads")} threads).')
    return '\n'.join(lines)
