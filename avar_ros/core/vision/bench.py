"""`avar bench vision`: per-window latency of conf1..conf4 (numpy, torch) against an ST-GCN.

Everything runs on one thread (torch.set_num_threads(1), BLAS limited to 1) at batch 1 on the same
windows: SYNTHETIC clips refined and windowed as in training. conf1..conf4 other than the model
file's own configuration get random weights (latency does not depend on the values).
"""
import time
from collections import deque
from typing import Dict, List

import numpy as np
import torch
from torch import nn

from avar_ros.core.skeleton.body25 import BODY_25, NUM_JOINTS
from avar_ros.core.vision.classifier import VisionClassifier, window_features
from avar_ros.core.vision.config import CONFIG_NAMES, resolve_config
from avar_ros.core.vision.graph_network import build_network
from avar_ros.core.vision.model_file import load_model, VisionModel
from avar_ros.core.vision.numpy_model import NumpyGraphNetwork
from avar_ros.core.vision.torch_backend import network_arrays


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
    def __init__(self, c_in: int, c_out: int, adjacency: torch.Tensor, stride: int = 1,
                 residual: bool = True):
        super().__init__()
        self.register_buffer('adjacency', adjacency)
        self.importance = nn.Parameter(torch.ones_like(adjacency))
        self.gcn = nn.Conv2d(c_in, c_out * len(adjacency), 1)
        self.tcn = nn.Sequential(nn.BatchNorm2d(c_out), nn.ReLU(), nn.Conv2d(
            c_out, c_out, (9, 1), (stride, 1), (4, 0)), nn.BatchNorm2d(c_out), nn.Dropout(0.5))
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
    """ST-GCN (Yan et al. 2018) at its usual size: 10 blocks, 64 (x4), 128 (x3), 256 (x3) channels.

    Input (N, 3, T, 25) joint positions; temporal kernel 9, stride 2 at blocks 5 and 8; global
    average pooling and a 1x1 convolution to the class logits.
    """

    def __init__(self, num_classes: int, in_channels: int = 3):
        """Build the network over the BODY_25 adjacency."""
        super().__init__()
        adjacency = torch.from_numpy(spatial_adjacency())
        self.data_bn = nn.BatchNorm1d(in_channels * NUM_JOINTS)
        plan = [(in_channels, 64, 1, False), (64, 64, 1, True), (64, 64, 1, True),
                (64, 64, 1, True), (64, 128, 2, True), (128, 128, 1, True), (128, 128, 1, True),
                (128, 256, 2, True), (256, 256, 1, True), (256, 256, 1, True)]
        self.blocks = nn.ModuleList(_STGCNBlock(a, b, adjacency, s, r) for a, b, s, r in plan)
        self.fc = nn.Conv2d(256, num_classes, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Map (N, C, T, V) to (N, num_classes) logits."""
        n, c, t, v = x.shape
        x = self.data_bn(x.permute(0, 3, 1, 2).reshape(n, v * c, t))
        x = x.reshape(n, v, c, t).permute(0, 2, 3, 1)
        for block in self.blocks:
            x = block(x)
        return self.fc(x.mean((2, 3), keepdim=True)).flatten(1)


def _timed(fn, inputs: List, warmup: int = 20) -> np.ndarray:
    for x in inputs[:warmup]:
        fn(x)
    times = []
    for x in inputs:
        start = time.perf_counter()
        fn(x)
        times.append(time.perf_counter() - start)
    return np.asarray(times) * 1e3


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
        best = min(_timed(lambda _: fn(), [None] * repeats, warmup=1))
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
        t_numpy = _timed(lambda x: numpy_net(x, zeros), inputs)
        with torch.no_grad():
            t_torch = _timed(lambda x: network(torch.from_numpy(x), torch.from_numpy(zeros)),
                             inputs)
        rows.append((f'{conf} numpy', params, flops, t_numpy, peak['numpy']))
        rows.append((f'{conf} torch', params, flops, t_torch, peak['torch']))
    classifier = VisionClassifier(model)
    t_total = _timed(lambda w: classifier.probabilities([w]), windows)
    for frames in (model.n_frames, int(round(model.window_duration * 30))):
        baseline = STGCN(len(model.classes)).eval()
        x = torch.randn(1, 3, frames, NUM_JOINTS)
        with torch.no_grad():
            t_base = _timed(lambda _: baseline(x), [None] * min(count, 100))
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
