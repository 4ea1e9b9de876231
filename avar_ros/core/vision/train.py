"""Training and evaluation of the visual model (SPEC 3 "Training the visual model").

Raw clips are refined exactly as the pose_refiner node does (`PoseRefiner.refine_sequence`), cut
into windows by the same `SlidingWindows` the vision node uses, labelled by the majority of their
frames, resampled to n_frames and turned into body-frame window graphs. Clips (not windows: windows
of one clip overlap) are split 70/20/10, stratified by label, with a seed. Training windows get
the class-balancing augmentation, speed variants, and fresh on-the-fly augmentation every epoch
(`augment.py`); then Adam on cross-entropy averaged over the message-passing steps plus L2, early
stopping on validation loss, and the best epoch's weights are kept (optionally refitted on
training and validation windows: `train`, `refit_wanted`).
"""
import copy
import time
from collections import Counter
from dataclasses import asdict, dataclass, field, replace
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import torch

from avar_ros.core.activities import load_activities
from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.skeleton.body25 import JOINT_INDEX
from avar_ros.core.vision.augment import augment, Augmentation
from avar_ros.core.vision.classifier import softmax
from avar_ros.core.vision.config import resolve_config
from avar_ros.core.vision.features import node_features, resample
from avar_ros.core.vision.graph_network import build_network
from avar_ros.core.vision.model_file import VisionModel
from avar_ros.core.vision.torch_backend import network_arrays
from avar_ros.core.stamps import seconds_to_ns
from avar_ros.core.vision.window import SlidingWindows

SPLITS = ('train', 'val', 'test')
SPLIT_MODES = ('auto', 'clips', 'time')
CLIP_SPLIT_MIN = 10   # clips in the smallest class below which the split is by time
VAL_FRACTION = 0.3    # later share of each clip that validates in the time split
NOSE = JOINT_INDEX['Nose']


@dataclass
class TrainOptions:
    """Everything a training run depends on (recorded in the model file).

    window_duration, train_hop and min_frames of 0, mirror and limb_dropout None are derived from
    the data (`derive_timing`); the model file records the values used.
    """

    arch: str = 'gn'               # 'gn' graph network (conf, steps) or 'stgcn' (stgcn.py)
    conf: str = 'conf1'
    steps: int = 2
    n_frames: int = 10
    window_duration: float = 0.0   # s; 0 = from the clip durations (<= 2 s)
    train_hop: float = 0.0         # s between training windows of a clip; 0 = a quarter window
    min_frames: int = 0            # fewest frames of a window; 0 = from the frame rate (<= 8)
    max_missing_fraction: float = 0.7
    epochs: int = 60
    patience: int = 8              # epochs without a better validation loss before stopping
    stop_windows: int = 600        # validation windows whose loss stops early (0 = all)
    batch_size: int = 32
    lr: float = 2e-3
    lr_decay: float = 1.0          # factor on the learning rate after every epoch
    ema: float = 0.99              # decay of an average of the weights per step; 0 = none
    beta1: float = 0.9
    beta2: float = 0.99
    l2: float = 1e-4               # weight of the sum of squared weights in the loss
    dropout: Optional[float] = None  # overrides the configuration's block dropouts
    augment: bool = True           # class balancing, on-the-fly augmentation, speed variants
    speed: float = 0.2             # speed variants at 1 / (1 + speed) and 1 + speed
    mirror: Optional[float] = None  # left/right mirrored share; None = `mirror_probability`
    limb_dropout: Optional[float] = None  # windows losing a limb, per limb; None = derived
    epoch_windows: int = 1000      # training windows drawn per epoch (with replacement if fewer)
    split: str = 'auto'            # 'clips' 70/20/10, 'time' (early/later part of each clip), auto
    refit: str = 'off'             # 'on' retrain on train + val, 'off', 'auto' = on for 'time'
    seed: int = 0
    threads: int = 1               # torch threads; reproducible for a fixed count


def mirror_probability(options: TrainOptions) -> float:
    """Return the share of mirrored training windows: `options.mirror`, else from the split.

    0 for the time split: a few recordings per class, whose classes may differ by side (right arm
    up / left arm up); mirroring them cost 3-5 points on the 2D stand-ins (docs/vision.md). 0.5
    otherwise (many clips: left-handed people do the same activities).
    """
    if options.mirror is not None:
        return options.mirror
    return 0.0 if options.split == 'time' else 0.5


def limb_dropout_share(options: TrainOptions) -> float:
    """Return the share of training windows that lose a limb's outer joints, per limb.

    `options.limb_dropout`, else 0.05 for the time split and 0 otherwise. A few recordings per
    class show a few occlusions only; on a 2D stand-in of held postures the network then called
    left_up both_up or left_side in the later windows where the right or the left arm was lost,
    where a random forest on summaries did not (96.2 vs 98.5 %; 98.5 % with it). Many clips of
    a class bring their own occlusions: there it cost 0.2-0.8 points of synthetic validation
    accuracy (docs/vision.md, "Limb dropout").
    """
    if options.limb_dropout is not None:
        return options.limb_dropout
    return 0.05 if options.split == 'time' else 0.0


def refit_wanted(options: TrainOptions) -> bool:
    """Return whether to retrain on training + validation windows ('auto': the time split).

    The time split's validation part is the later 30 % of each of a few recordings, the part
    nearest to what a user tests on; a clip split has data enough to leave it out.

    Raises:
        ValueError: refit is none of 'auto', 'on', 'off'.
    """
    if options.refit not in ('auto', 'on', 'off'):
        raise ValueError(f"refit must be 'auto', 'on' or 'off', got {options.refit!r}")
    return options.split == 'time' if options.refit == 'auto' else options.refit == 'on'


def derive_timing(sequences: Sequence[SkeletonSequence], options: TrainOptions) -> TrainOptions:
    """Fill split, window_duration, train_hop, min_frames, mirror, limb_dropout ('auto', 0, None).

    The split is by time when a class has fewer than CLIP_SPLIT_MIN clips (`split_mode`). The
    window is 2 s, or less when the shorter clips (20th percentile) are short: half their
    duration for the clip split, 0.8 of their validation part (the later VAL_FRACTION) for the
    time split, so that short real clips still give several windows; at least 0.5 s. min_frames is
    half the frames such a window holds at the lower frame rates (10th percentile), 3 to 8.
    """
    out = copy.copy(options)
    out.split = split_mode(sequences, options.split)
    durations = np.array([s.duration for s in sequences if len(s) > 1])
    rates = np.array([(len(s) - 1) / s.duration for s in sequences
                      if len(s) > 1 and s.duration > 0])
    if not len(durations):
        raise ValueError('no clip with two or more frames')
    if not out.window_duration:
        share = 0.8 * VAL_FRACTION if out.split == 'time' else 0.5  # margin: dropped frames
        out.window_duration = float(np.clip(share * np.percentile(durations, 20), 0.5, 2.0))
        out.window_duration = round(out.window_duration, 2)
    if not out.train_hop:
        out.train_hop = round(out.window_duration / 4, 3)
    if not out.min_frames:
        frames = 0.5 * out.window_duration * np.percentile(rates, 10)
        out.min_frames = int(np.clip(np.floor(frames), 3, 8))
    out.mirror = mirror_probability(out)
    out.limb_dropout = limb_dropout_share(out)
    return out


def clip_label(sequence: SkeletonSequence) -> Optional[str]:
    """Return the most frequent frame label of a clip (None when it has none)."""
    labels = [] if sequence.labels is None else sequence.labels[sequence.labels != NO_LABEL]
    return Counter(labels).most_common(1)[0][0] if len(labels) else None


def split_mode(sequences: Sequence[SkeletonSequence], split: str = 'auto') -> str:
    """Return 'clips' or 'time'; 'auto' is 'time' when a class has < CLIP_SPLIT_MIN clips.

    A clip split of a few clips per class trains on one or two of them; small real sets are
    tested on the later part of each recording, so they are split that way.

    Raises:
        ValueError: unknown split.
    """
    if split not in SPLIT_MODES:
        raise ValueError(f'split must be one of {list(SPLIT_MODES)}, got {split!r}')
    if split != 'auto':
        return split
    counts = Counter(clip_label(s) for s in sequences)
    counts.pop(None, None)
    return 'time' if not counts or min(counts.values()) < CLIP_SPLIT_MIN else 'clips'


def time_parts(sequence: SkeletonSequence) -> Tuple[SkeletonSequence, SkeletonSequence]:
    """Cut a clip at 1 - VAL_FRACTION of its duration: (early part, later part)."""
    cut = int(np.searchsorted(sequence.stamps, sequence.stamps[0]
                              + (1 - VAL_FRACTION) * sequence.duration))

    def part(keep: slice) -> SkeletonSequence:
        return SkeletonSequence(
            sequence.stamps[keep], sequence.frames[keep], sequence.is_3d,
            None if sequence.person_ids is None else sequence.person_ids[keep],
            None if sequence.labels is None else sequence.labels[keep], source=sequence.source)
    return part(slice(0, cut)), part(slice(cut, None))


@dataclass
class WindowData:
    """Resampled training windows.

    Attributes:
        stamps: (W, n_frames) seconds.
        joints: (W, n_frames, 25, 4).
        labels: (W,) int class index.
        clips: (W,) int index of the clip each window came from.
        clip_labels: (num_clips,) int class index of each clip.
        speeds: (W,) playback speed of each window (1 = as recorded).
        is_3d: whether the skeletons are metric 3D.
        skipped: count of windows skipped per reason.
        split: (W,) 0 = train, 1 = val, 2 = test of each window, or None (split by clip).
    """

    stamps: np.ndarray
    joints: np.ndarray
    labels: np.ndarray
    clips: np.ndarray
    clip_labels: np.ndarray
    speeds: np.ndarray
    is_3d: bool = True
    skipped: Dict[str, int] = field(default_factory=dict)
    split: Optional[np.ndarray] = None

    def subset(self, mask: np.ndarray) -> 'WindowData':
        """Return the windows where `mask` is true."""
        return WindowData(self.stamps[mask], self.joints[mask], self.labels[mask],
                          self.clips[mask], self.clip_labels, self.speeds[mask], self.is_3d,
                          dict(self.skipped), None if self.split is None else self.split[mask])

    def window_split(self, seed: int) -> np.ndarray:
        """Return the (W,) split of each window: its own, else its clip's (`split_clips`)."""
        if self.split is not None:
            return self.split
        return split_clips(self.clip_labels, seed)[self.clips]


def class_list(labels: Sequence[str]) -> List[str]:
    """Order data labels as config/activities.yaml does; labels it lacks follow, sorted."""
    known = [a.label for a in load_activities()]
    present = set(labels)
    return [c for c in known if c in present] + sorted(present - set(known))


def clip_windows(sequences: Sequence[SkeletonSequence], classes: Sequence[str],
                 options: TrainOptions, speeds: Sequence[float] = (1.0,)) -> WindowData:
    """Refine, window, label and resample every clip; timing options must be set.

    For a speed s != 1 the windows span s x window_duration seconds and their stamps are divided
    by s: the motion played back s times faster (training augmentation).

    Raises:
        ValueError: no window survived.
    """
    index = {c: i for i, c in enumerate(classes)}
    out = {k: [] for k in ('stamps', 'joints', 'labels', 'clips', 'speeds')}
    clip_labels, skipped = [], Counter()
    for clip, sequence in enumerate(sequences):
        stamps, joints = PoseRefiner().refine_sequence(sequence)
        frame_labels = sequence.labels[np.searchsorted(seconds_to_ns(sequence.stamps), stamps)]
        clip_label = Counter(frame_labels[frame_labels != NO_LABEL]).most_common(1)
        clip_labels.append(index.get(clip_label[0][0], -1) if clip_label else -1)
        for speed in speeds:
            windower = SlidingWindows(options.window_duration * speed, options.train_hop * speed,
                                      options.min_frames, options.max_missing_fraction)
            for window in windower.windows(stamps, joints):
                labels = frame_labels[np.isin(stamps, window.stamps)]
                labels = labels[labels != NO_LABEL]
                if window.skip_reason or not len(labels):
                    if speed == 1.0:
                        skipped[window.skip_reason or 'no_label'] += 1
                    continue
                label = Counter(labels).most_common(1)[0][0]
                if label not in index:
                    skipped['unknown_label'] += speed == 1.0
                    continue
                times, resampled = resample(window.seconds, window.joints, options.n_frames)
                for key, value in (('stamps', times / speed), ('joints', resampled),
                                   ('labels', index[label]), ('clips', clip),
                                   ('speeds', speed)):
                    out[key].append(value)
    if not out['labels']:
        raise ValueError(f'no usable window in {len(sequences)} clips (skipped: {dict(skipped)})')
    return WindowData(np.stack(out['stamps']), np.stack(out['joints']).astype(np.float32),
                      np.asarray(out['labels']), np.asarray(out['clips']),
                      np.asarray(clip_labels), np.asarray(out['speeds'], np.float64),
                      all(s.is_3d for s in sequences), dict(skipped))


def dataset_windows(sequences: Sequence[SkeletonSequence], classes: Sequence[str],
                    options: TrainOptions, speeds: Sequence[float] = (1.0,)) -> WindowData:
    """Windows of a dataset with their split; timing options and the split mode must be set.

    Split 'time': the early part of each clip (`time_parts`) gives training windows, the later
    part validation windows (no test split: with few clips per class every clip trains); a
    window never spans both parts. Validation keeps its speed variants for a refit (`train`).
    Split 'clips': `clip_windows`, split later by clip.
    """
    if options.split != 'time':
        return clip_windows(sequences, classes, options, speeds)
    parts = [time_parts(s) for s in sequences]
    early = clip_windows([p[0] for p in parts], classes, options, speeds)
    later = clip_windows([p[1] for p in parts], classes, options, speeds)
    return WindowData(*(np.concatenate([getattr(early, k), getattr(later, k)]) for k in (
        'stamps', 'joints', 'labels')), np.concatenate([early.clips, later.clips]),
        early.clip_labels, np.concatenate([early.speeds, later.speeds]), early.is_3d,
        dict(Counter(early.skipped) + Counter(later.skipped)),
        np.repeat([0, 1], [len(early.labels), len(later.labels)]))


def split_clips(clip_labels: np.ndarray, seed: int,
                fractions=(0.7, 0.2, 0.1)) -> np.ndarray:
    """Assign each clip to 0 = train, 1 = val, 2 = test, stratified by label, with a seed.

    Every class with >= 3 clips gets at least one clip in each split.
    """
    rng = np.random.default_rng(seed)
    split = np.zeros(len(clip_labels), np.int64)
    for label in np.unique(clip_labels):
        members = rng.permutation(np.flatnonzero(clip_labels == label))
        n = len(members)
        n_val = max(int(round(fractions[1] * n)), 1 if n >= 3 else 0)
        n_test = max(int(round(fractions[2] * n)), 1 if n >= 3 else 0)
        split[members[n - n_val - n_test:n - n_test]] = 1
        split[members[n - n_test:]] = 2
    return split


def window_nose(joints: np.ndarray) -> np.ndarray:
    """Return the mean detected nose position of each window: (W, n, 25, 4) -> (W, 3)."""
    seen = (joints[:, :, NOSE, 3] > 0)[..., None]
    total = np.maximum(seen.sum(1), 1)
    return (joints[:, :, NOSE, :3] * seen).sum(1) / total


def balance_augment(data: WindowData, rng: np.random.Generator) -> WindowData:
    """Class-balancing augmentation (thesis 5.2.1): translated copies, more for small classes.

    Per class a normal distribution is fitted to the nose position; the class threshold is its
    size / the largest class's size. Each window draws p ~ U(0, 1); if p >= its threshold, a copy
    translated by (nose drawn from its class's normal - its own nose) is added (detected joints
    only). The largest class is never copied.
    """
    noses = window_nose(data.joints)
    counts = np.bincount(data.labels)
    threshold = counts / counts.max()
    copies = []
    for label in np.unique(data.labels):
        members = np.flatnonzero(data.labels == label)
        if len(members) < 2:
            continue
        mean, cov = noses[members].mean(0), np.cov(noses[members].T)
        for i in members:
            if rng.uniform() >= threshold[label]:
                shift = rng.multivariate_normal(mean, cov) - noses[i]
                joints = data.joints[i].copy()
                seen = joints[..., 3] > 0
                joints[..., :3][seen] += shift.astype(np.float32)
                copies.append((i, joints))
    if not copies:
        return data
    index = np.array([i for i, _ in copies])
    return WindowData(np.concatenate([data.stamps, data.stamps[index]]),
                      np.concatenate([data.joints, np.stack([j for _, j in copies])]),
                      np.concatenate([data.labels, data.labels[index]]),
                      np.concatenate([data.clips, data.clips[index]]),
                      data.clip_labels, np.concatenate([data.speeds, data.speeds[index]]),
                      data.is_3d, dict(data.skipped))


def metrics(probabilities: np.ndarray, labels: np.ndarray, num_classes: int) -> dict:
    """Accuracy, relaxed top-3 accuracy and the confusion matrix (rows true, columns predicted)."""
    predicted = probabilities.argmax(1)
    top3 = np.argsort(-probabilities, 1)[:, :3]
    confusion = np.zeros((num_classes, num_classes), np.int64)
    np.add.at(confusion, (labels, predicted), 1)
    return {'accuracy': float(np.mean(predicted == labels)),
            'top3_accuracy': float(np.mean((top3 == labels[:, None]).any(1))),
            'windows': int(len(labels)), 'confusion': confusion.tolist()}


def stopping_windows(count: int, limit: int, seed: int) -> np.ndarray:
    """Return the indices of the validation windows whose loss decides the early stopping.

    All of them up to `limit` (0: no limit), else a seeded draw of `limit`: the pass over the
    validation windows after every epoch took as long as the epoch's training steps on the 1881
    windows of a 300-clips-per-class set. The learning curves show the draw; the validation
    figures a run reports use every window.
    """
    if limit <= 0 or count <= limit:
        return np.arange(count)
    return np.sort(np.random.default_rng(seed).choice(count, limit, replace=False))


EVAL_BATCH = 64  # windows per eval-mode pass: one pass over thousands took twice as long


class Trainer:
    """One training run: seeded, deterministic on CPU for a fixed thread count."""

    def __init__(self, classes: Sequence[str], options: TrainOptions):
        """Seed everything and build the network and optimiser."""
        self.classes, self.options = list(classes), options
        torch.manual_seed(options.seed)
        torch.use_deterministic_algorithms(True)
        torch.set_num_threads(options.threads)
        overrides = {'steps': options.steps}
        if options.dropout is not None:
            overrides.update(nmlp={'dropout': options.dropout},
                             tabcnn={'dropout': options.dropout})
        if options.arch == 'stgcn':
            from avar_ros.core.vision.stgcn import build_stgcn, stgcn_config
            self.config = stgcn_config({} if options.dropout is None
                                       else {'dropout': options.dropout})
            self.network = build_stgcn(self.config, len(classes))
        elif options.arch == 'gn':
            self.config = resolve_config(options.conf, overrides)
            self.network = build_network(self.config, len(classes))
        else:
            raise ValueError(f"arch must be 'gn' or 'stgcn', got {options.arch!r}")
        self.optimiser = torch.optim.Adam(self.network.parameters(), lr=options.lr,
                                          betas=(options.beta1, options.beta2))
        self.history: Dict[str, list] = {k: [] for k in (
            'train_loss', 'val_loss', 'train_accuracy', 'val_accuracy')}
        self.best_epoch = -1

    def _loss(self, outputs, labels) -> torch.Tensor:
        return sum(torch.nn.functional.cross_entropy(o, labels) for o in outputs) / len(outputs)

    def _l2(self) -> torch.Tensor:
        return sum((p ** 2).sum() for p in self.network.parameters() if p.ndim > 1)

    def evaluate_features(self, features: torch.Tensor, labels: torch.Tensor,
                          network: Optional[torch.nn.Module] = None):
        """Return (loss averaged over steps, accuracy of the last step) in eval mode."""
        outputs = self._outputs(self.network if network is None else network, features)
        return float(self._loss(outputs, labels)), float(
            (outputs[-1].argmax(1) == labels).float().mean())

    def fit(self, epoch_data: Callable[[int], Tuple[np.ndarray, np.ndarray]],
            val_x: np.ndarray, val_y: np.ndarray, progress: bool = True,
            keep_last: bool = False) -> None:
        """Train with early stopping on validation loss; keep the best epoch's weights.

        With `ema` > 0 an exponential moving average of the weights (updated after every step)
        is what is validated and kept.

        Args:
            epoch_data: epoch -> ((W, N, 9) normalised node features, (W,) class indices) of
                that epoch's (freshly augmented) training windows.
            val_x: (V, N, 9) features of the validation windows (at most `stop_windows` of
                them are evaluated after each epoch: `stopping_windows`).
            val_y: (V,) their class indices.
            progress: show a tqdm bar over epochs.
            keep_last: no early stopping: run every epoch and keep the last one's weights.
        """
        from tqdm import tqdm
        opts = self.options
        keep = stopping_windows(len(val_y), opts.stop_windows, opts.seed)
        vx, vy = torch.from_numpy(val_x[keep]), torch.from_numpy(val_y[keep])
        generator = torch.Generator().manual_seed(opts.seed)
        schedule = torch.optim.lr_scheduler.ExponentialLR(self.optimiser, opts.lr_decay)
        best, best_state, waited = float('inf'), None, 0
        average = copy.deepcopy(self.network) if opts.ema > 0 else None
        bar = tqdm(range(opts.epochs), desc=f'train {self.config["name"]}', disable=not progress,
                   unit='epoch')
        for epoch in bar:
            train_x, train_y = epoch_data(epoch)
            x, y = torch.from_numpy(train_x), torch.from_numpy(train_y)
            self.network.train()
            order = torch.randperm(len(x), generator=generator)
            losses, correct = [], 0
            for start in range(0, len(x), opts.batch_size):
                batch = order[start:start + opts.batch_size]
                outputs = self.network(x[batch], torch.zeros(len(batch), len(self.classes)))
                loss = self._loss(outputs, y[batch])
                self.optimiser.zero_grad()
                (loss + opts.l2 * self._l2()).backward()
                self.optimiser.step()
                if average is not None:
                    with torch.no_grad():
                        for kept, live in zip(average.parameters(), self.network.parameters()):
                            kept.lerp_(live, 1.0 - opts.ema)
                        for kept, live in zip(average.buffers(), self.network.buffers()):
                            kept.copy_(live)
                losses.append(loss.item() * len(batch))
                correct += int((outputs[-1].argmax(1) == y[batch]).sum())
            schedule.step()
            val_loss, val_accuracy = self.evaluate_features(vx, vy, average)
            self.history['train_loss'].append(sum(losses) / len(x))
            self.history['train_accuracy'].append(correct / len(x))
            self.history['val_loss'].append(val_loss)
            self.history['val_accuracy'].append(val_accuracy)
            bar.set_postfix(val_loss=f'{val_loss:.3f}', val_acc=f'{val_accuracy:.2f}')
            if val_loss < best or keep_last:
                best, waited, self.best_epoch = val_loss, 0, epoch
                best_state = copy.deepcopy(
                    (self.network if average is None else average).state_dict())
            else:
                waited += 1
                if waited >= opts.patience:
                    break
        self.network.load_state_dict(best_state)
        self.network.eval()

    def step_outputs(self, features: np.ndarray) -> List[np.ndarray]:
        """Return the decoder output (logits) after every step: list of (W, C)."""
        return [o.numpy() for o in self._outputs(self.network, torch.from_numpy(features))]

    def _outputs(self, network: torch.nn.Module, features: torch.Tensor) -> List[torch.Tensor]:
        """Return every step's eval-mode logits of (W, N, 9) features, EVAL_BATCH at a time."""
        network.eval()
        with torch.no_grad():
            chunks = [network(x, torch.zeros(len(x), len(self.classes)))
                      for x in torch.split(features, EVAL_BATCH)]
        return [torch.cat(step) for step in zip(*chunks)]


@dataclass
class TrainResult:
    """What a training run produced."""

    model: VisionModel
    trainer: Trainer
    test_metrics: dict
    val_metrics: dict
    test_features: np.ndarray
    test_labels: np.ndarray
    seconds: float
    held_out: str = 'test'   # the split of test_metrics/features: 'test', or 'val' if no test
    before_refit: Optional[VisionModel] = None  # the first run's model, when refitted


def normalisation(features: np.ndarray):
    """Return per-feature mean and std (std floored at 1e-6) over all windows and nodes."""
    flat = features.reshape(-1, features.shape[-1]).astype(np.float64)
    return flat.mean(0).astype(np.float32), np.maximum(flat.std(0), 1e-6).astype(np.float32)


def speed_variants(options: TrainOptions) -> Tuple[float, ...]:
    """Playback speeds of the training windows (1 only without augmentation)."""
    if not options.augment or options.speed <= 0:
        return (1.0,)
    return (1.0 / (1.0 + options.speed), 1.0, 1.0 + options.speed)


def _training_stream(part: WindowData, options: TrainOptions, rng: np.random.Generator):
    """Return (mean, std, epoch -> (x, y), copies): normalisation, fresh windows per epoch.

    The windows get the class-balancing copies (their count is returned) once, then every epoch
    `epoch_windows` of them are drawn and augmented on the fly (`options.augment`).
    """
    count = len(part.labels)
    part = balance_augment(part, rng) if options.augment else part
    mean, std = normalisation(node_features(part.stamps, part.joints, part.is_3d))

    def epoch_data(epoch: int):
        total = len(part.labels)
        pick = rng.choice(total, options.epoch_windows, replace=total < options.epoch_windows)
        joints = part.joints[pick]
        if options.augment:
            joints = augment(joints, part.is_3d, rng,
                             Augmentation(mirror=mirror_probability(options),
                                          limb_dropout=limb_dropout_share(options)))
        x = (node_features(part.stamps[pick], joints, part.is_3d) - mean) / std
        return x.astype(np.float32), part.labels[pick]
    return mean, std, epoch_data, len(part.labels) - count


def train(data: WindowData, classes: Sequence[str], options: TrainOptions,
          data_info: Optional[dict] = None, progress: bool = True) -> TrainResult:
    """Split, augment, normalise, train and evaluate; return the model and its figures.

    `data` holds the windows of every speed variant; validation and test use speed 1 only. With
    a refit (`refit_wanted`) the model is a second network trained on training + validation
    windows for the first one's best epoch count; the figures on validation stay the first's.
    """
    start = time.perf_counter()
    refit = refit_wanted(options)
    split = data.window_split(options.seed)
    recorded = data.speeds == 1.0
    parts = {name: data.subset((split == i) & (recorded | (i == 0)))
             for i, name in enumerate(SPLITS)}
    needed = SPLITS if data.split is None else SPLITS[:2]
    if any(len(parts[name].labels) == 0 for name in needed):
        raise ValueError(f'a split is empty ({ {k: len(v.labels) for k, v in parts.items()} }): '
                         'give at least 3 clips per class, or longer clips')
    rng = np.random.default_rng(options.seed)
    is_3d = data.is_3d
    held_out = 'test' if len(parts['test'].labels) else 'val'
    raw = {name: node_features(parts[name].stamps, parts[name].joints, is_3d)
           for name in ('val', held_out)}
    mean, std, epoch_data, copies = _training_stream(parts['train'], options, rng)
    feats = {k: ((v - mean) / std).astype(np.float32) for k, v in raw.items()}
    trainer = Trainer(classes, options)
    trainer.fit(epoch_data, feats['val'], parts['val'].labels, progress)
    val = metrics(softmax(trainer.step_outputs(feats['val'])[-1]), parts['val'].labels,
                  len(classes))
    chosen = {'epochs_run': len(trainer.history['val_loss']), 'best_epoch': trainer.best_epoch}
    first = None
    if refit:  # val is the first run's: the refit trains on it
        first = (trainer.config, mean, std, network_arrays(trainer.network))
        whole = data.subset(split <= 1)
        mean, std, epoch_data, copies = _training_stream(whole, options, rng)
        feats = {k: ((v - mean) / std).astype(np.float32) for k, v in raw.items()}
        trainer = Trainer(classes, replace(options, epochs=trainer.best_epoch + 1))
        trainer.fit(epoch_data, feats['val'], parts['val'].labels, progress, keep_last=True)
        parts['train'] = whole
    seconds = time.perf_counter() - start
    test = val if held_out == 'val' else metrics(
        softmax(trainer.step_outputs(feats['test'])[-1]), parts['test'].labels, len(classes))
    info = {
        'options': asdict(options), 'data': data_info or {}, 'torch': torch.__version__,
        'windows': {k: int(len(v.labels)) for k, v in parts.items()},
        'augmented_copies': int(copies),
        'clips': {k: int(len(np.unique(parts[k].clips))) for k in SPLITS},
        'skipped_windows': data.skipped, **chosen, 'refit': refit,
        'training_seconds': round(seconds, 1),
        'test': test if held_out == 'test' else {}, 'validation': {
            k: v for k, v in val.items() if k != 'confusion'},
    }

    def model(config, mean, std, weights, info):
        return VisionModel(config=config, classes=list(classes), n_frames=options.n_frames,
                           window_duration=options.window_duration, hop=options.window_duration,
                           is_3d=is_3d, feature_mean=mean, feature_std=std, weights=weights,
                           info=info, arch=options.arch)
    final = model(trainer.config, mean, std, network_arrays(trainer.network), info)
    return TrainResult(final, trainer, test, val, feats[held_out], parts[held_out].labels,
                       seconds, held_out,
                       None if first is None else model(*first, {**info, 'refit': False}))
