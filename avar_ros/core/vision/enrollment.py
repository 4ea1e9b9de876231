"""A vision model with its open-set head: 'unknown' answers and classes enrolled from examples."""
import threading
from collections import deque
from dataclasses import replace
from pathlib import Path
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import Prediction, UNKNOWN
from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.core.vision.augment import MIRROR
from avar_ros.core.vision.classifier import softmax, VisionClassifier, window_features
from avar_ros.core.vision.model_file import save_model
from avar_ros.core.vision.openset import DEFAULT_SUMMARY, enrol, OpenSetHead, window_summary

# Examples are cut with a tenth of the window as hop, and also played back slower and faster
# (windows of speed x the duration, restamped to the duration, as in training): one clip of a
# few seconds then gives some thirty windows. Their mirrored copies give the class's second mean.
EXAMPLE_HOP_FRACTION = 0.1
EXAMPLE_SPEEDS = (1 / 1.2, 1.0, 1.2)
# Calibration and test windows: a quarter window as hop.
CALIBRATION_HOP_FRACTION = 0.25
BATCH = 256  # windows per forward pass when embedding many
STAMP_SLACK_NS = 50_000_000  # a span may reach this far past the buffered frames (a 20 fps frame)


def reject_rule(reject_threshold: float) -> str:
    """Describe what `reject_threshold` means (the vision_classifier parameter's semantics)."""
    if reject_threshold < 0:
        return 'never reject'
    if reject_threshold == 0:
        return "the model file's fitted open-set threshold"
    return f'best probability below {reject_threshold:g}'


class OpenWorldClassifier:
    """Classifies windows over the base and enrolled classes; rejects with the fitted score."""

    def __init__(self, classifier: VisionClassifier):
        """Read the open-set head of the classifier's model file (none: never 'unknown').

        Raises:
            ValueError: the model file's open_set entry is malformed.
        """
        self.classifier = classifier
        self.model = classifier.model
        self.head: Optional[OpenSetHead] = None
        if self.model.open_set:
            dimension = embed(classifier, _probe_window(self.model))[0].shape[-1]
            self.head = OpenSetHead.from_json(self.model.open_set, self.model.classes, dimension)

    @classmethod
    def load(cls, path, backend: str = 'numpy') -> 'OpenWorldClassifier':
        """Load a model file and its open-set head."""
        return cls(VisionClassifier.load(path, backend))

    @property
    def labels(self) -> List[str]:
        """Base classes, then enrolled ones."""
        return self.head.labels if self.head else list(self.model.classes)

    def verbs(self) -> List[Tuple[str, str, Tuple[str, ...]]]:
        """Return (label, verb, synonyms) of the enrolled classes."""
        return [(e.label, e.verb, e.synonyms) for e in self.head.enrolled] if self.head else []

    def embeddings(self, windows: Sequence[tuple]):
        """Return (B, D) embeddings, (B, C) base logits and (B, S) summaries of windows."""
        return embed(self.classifier, windows, self.head.summary if self.head else DEFAULT_SUMMARY)

    def outputs(self, windows: Sequence[tuple]):
        """Return (B, C + K) logits, (B,) open-set scores (None: no head), (B, D) embeddings."""
        embeddings, base, summaries = self.embeddings(windows)
        if self.head is None:
            return np.asarray(base, np.float64), None, embeddings
        logits = self.head.logits(base, embeddings, summaries)
        return logits, self.head.scores(logits, embeddings, summaries), embeddings

    def probabilities(self, windows: Sequence[tuple]) -> np.ndarray:
        """Return (B, C + K) probabilities."""
        return softmax(self.outputs(windows)[0])

    def decide(self, logits: np.ndarray, scores: Optional[np.ndarray],
               reject_threshold: float = 0.0) -> Tuple[np.ndarray, np.ndarray]:
        """Return (B, C + K) probabilities and (B,) bool rejected, under `reject_rule`."""
        p = softmax(logits)
        if reject_threshold < 0:
            return p, np.zeros(len(p), bool)
        if reject_threshold > 0:
            return p, p.max(-1) < reject_threshold
        if scores is None:
            return p, np.zeros(len(p), bool)
        return p, scores < self.head.threshold

    def predict(self, stamps: np.ndarray, joints: np.ndarray,
                reject_threshold: float = 0.0) -> Prediction:
        """Classify one window; 'unknown' when rejected (see `reject_rule`)."""
        logits, scores, _ = self.outputs([(stamps, joints)])
        p, rejected = self.decide(logits, scores, reject_threshold)
        best = int(np.argmax(p[0]))
        return Prediction(tuple(self.labels), p[0],
                          UNKNOWN if rejected[0] else self.labels[best], float(p[0, best]))

    def enrolled(self, label: str, verb: str, windows: Sequence[tuple],
                 provenance: Sequence[str], synonyms: Sequence[str] = (),
                 min_windows: int = 1) -> 'OpenWorldClassifier':
        """Return a new classifier with class `label` added from example windows.

        The windows' mirrored copies (`mirrored`) give the class's second mean.

        Raises:
            ValueError: no open-set head (fit one first: `avar train openset`), or see
            `openset.enrol`.
        """
        if self.head is None:
            raise ValueError('the model has no open-set head (prototypes); fit one first with '
                             '`avar train openset`')
        if len(windows) < max(min_windows, 1):
            raise ValueError(f'{len(windows)} example windows, need at least '
                             f'{max(min_windows, 1)}')
        embeddings, _, summaries = self.embeddings(windows)
        mirror_embeddings, _, mirror_summaries = self.embeddings(mirrored(windows))
        head = enrol(self.head, label, verb, embeddings, provenance, synonyms, min_windows,
                     summaries, (mirror_embeddings, mirror_summaries))
        return OpenWorldClassifier.with_head(self.classifier, head)

    @classmethod
    def with_head(cls, classifier: VisionClassifier, head: OpenSetHead) -> 'OpenWorldClassifier':
        """Return the classifier of `classifier`'s network with `head` (model file updated)."""
        model = replace(classifier.model, open_set=head.to_json())
        out = cls.__new__(cls)
        out.classifier = VisionClassifier(model, classifier.backend)
        out.model, out.head = model, head
        return out

    def save(self, path) -> Path:
        """Write the model file pair with the current head; return `path`."""
        save_model(path, self.model)
        return Path(path)


def same_network(a, b) -> bool:
    """Return whether two VisionModels have the same configuration, classes and weights."""
    return (a.config == b.config and list(a.classes) == list(b.classes)
            and set(a.weights) == set(b.weights)
            and all(np.array_equal(a.weights[k], b.weights[k]) for k in a.weights))


def load_with_enrolled(path, enrolled, backend: str = 'numpy'):
    """Load model `path`, or `enrolled` instead when that file exists and has the same network.

    Returns:
        (classifier, note): note says why `enrolled` was passed over, or which classes it added;
        empty when it does not exist.

    Raises:
        ValueError: `path` cannot be loaded.
    """
    classifier = OpenWorldClassifier.load(path, backend)
    if not Path(enrolled).is_file():
        return classifier, ''
    try:
        candidate = OpenWorldClassifier.load(enrolled, backend)
    except ValueError as err:
        return classifier, f'ignoring the enrolled model: {err}'
    if not same_network(candidate.model, classifier.model):
        return classifier, f'ignoring {enrolled}: its network is not that of {path}'
    return candidate, f'enrolled classes from {enrolled}: {candidate.verbs()}'


def embed(classifier: VisionClassifier, windows: Sequence[tuple],
          summary: str = DEFAULT_SUMMARY):
    """Return (B, D) embeddings, (B, C) base logits and (B, S) `window_summary` of windows."""
    parts = []
    for i in range(0, len(windows), BATCH):
        batch = windows[i:i + BATCH]
        e = classifier.embeddings(batch)
        parts.append((e, classifier.logits_from_embeddings(e),
                      window_summary(window_features(classifier.model, batch), summary)))
    return tuple(np.concatenate([p[k] for p in parts]) for k in range(3))


def _probe_window(model) -> List[tuple]:
    """One still window of the model's duration (to read the embedding size)."""
    stamps = np.linspace(0.0, model.window_duration, 10)
    joints = np.zeros((10, 25, 4), np.float32)
    joints[..., 3] = 1.0
    joints[..., 1] = np.linspace(0.0, 1.0, 25)[None]
    return [(stamps, joints)]


def frame_windows(stamps: np.ndarray, joints: np.ndarray, window_duration: float, hop: float,
                  min_frames: int = 8, max_missing_fraction: float = 0.7) -> List[tuple]:
    """Return the (stamps, joints) windows of refined frames that pass the skip rules."""
    from avar_ros.core.vision.window import SlidingWindows
    windows = SlidingWindows(window_duration, hop, min_frames, max_missing_fraction)
    return [(w.stamps, w.joints) for w in windows.windows(stamps, joints) if not w.skip_reason]


def refined_frames(sequence: SkeletonSequence):
    """Return (F,) int ns stamps and (F, 25, 4) joints, refined as the pose_refiner does."""
    return PoseRefiner().refine_sequence(sequence)


def enrolment_windows(stamps: np.ndarray, joints: np.ndarray, window_duration: float,
                      min_frames: int = 8, max_missing_fraction: float = 0.7) -> List[tuple]:
    """Cut refined frames (int ns stamps) into example windows at every EXAMPLE_SPEEDS.

    At speed s a window spans s x `window_duration` seconds, every EXAMPLE_HOP_FRACTION of
    that, and its stamps are divided by s (the motion played back s times faster).
    """
    from avar_ros.core.vision.window import SlidingWindows
    out = []
    for speed in EXAMPLE_SPEEDS:
        duration = speed * window_duration
        cut = SlidingWindows(duration, EXAMPLE_HOP_FRACTION * duration, min_frames,
                             max_missing_fraction).windows(stamps, joints)
        out += [(w.stamps[0] + np.round((w.stamps - w.stamps[0]) / speed).astype(np.int64),
                 w.joints) for w in cut if not w.skip_reason]
    return out


def clip_examples(sequence: SkeletonSequence, window_duration: float) -> List[tuple]:
    """Return the example windows (`enrolment_windows`) of one recording."""
    return enrolment_windows(*refined_frames(sequence), window_duration)


def mirrored(windows: Sequence[tuple]) -> List[tuple]:
    """Return copies of the windows with x -> -x and left and right joints swapped (augment.py)."""
    out = []
    for stamps, joints in windows:
        flipped = np.array(joints[:, MIRROR], np.float32)
        flipped[..., 0] *= -1.0
        out.append((stamps, flipped))
    return out


def labelled_windows(model, sequences: Sequence[SkeletonSequence], hop: Optional[float] = None,
                     refine: Callable = refined_frames):
    """Cut every clip into windows of the model's duration, every `hop` s.

    Default hop: CALIBRATION_HOP_FRACTION of the window. `refine` returns a clip's refined
    frames (`refined_frames`; a memo of it spares refining the same clips again).

    Returns:
        windows: list of (stamps, joints); labels: (W,) str, the clip's label; clips: (W,) int.
    """
    from avar_ros.core.data.dataset import sequence_label
    windows, labels, clips = [], [], []
    for index, sequence in enumerate(sequences):
        cut = frame_windows(*refine(sequence), model.window_duration,
                            hop or CALIBRATION_HOP_FRACTION * model.window_duration)
        windows += cut
        labels += [sequence_label(sequence)] * len(cut)
        clips += [index] * len(cut)
    return windows, np.asarray(labels), np.asarray(clips, np.int64)


def calibrate(classifier: VisionClassifier, known: Sequence[SkeletonSequence],
              unknown: Sequence[SkeletonSequence] = (), tpr: Optional[float] = None,
              score: Optional[str] = None, info: Optional[dict] = None,
              refine: Callable = refined_frames) -> OpenWorldClassifier:
    """Fit the open-set head of `classifier` on clips of its classes and of other motions.

    Every other clip of a class (by order) builds the prototypes, the rest fit temperature and
    threshold, so no window is judged by a prototype it helped build. `refine`: see
    `labelled_windows`.

    Raises:
        ValueError: a class of the model has fewer than 2 clips, or a clip's label is no class.
    """
    from avar_ros.core.vision.openset import DEFAULT_TPR, fit_open_set
    model = classifier.model
    windows, labels, clips = labelled_windows(model, known, refine=refine)
    strange = sorted(set(labels) - set(model.classes))
    if strange:
        raise ValueError(f'known clips labelled {strange}, which are no class of the model')
    index = np.array([model.classes.index(label) for label in labels])
    order = {}
    rank = np.array([order.setdefault(labels[i], {}).setdefault(c, len(order[labels[i]]))
                     for i, c in enumerate(clips)])
    embeddings, logits, summaries = embed(classifier, windows)
    unknown_windows = labelled_windows(model, unknown, refine=refine)[0] if unknown else []
    u_embeddings, u_logits, u_summaries = (embed(classifier, unknown_windows)
                                           if unknown_windows else (None, None, None))
    head = fit_open_set(logits, embeddings, index, model.classes, rank % 2 == 0, u_logits,
                        u_embeddings, tpr or DEFAULT_TPR, score, summaries, u_summaries,
                        DEFAULT_SUMMARY)
    head.fit.update(info or {})
    return OpenWorldClassifier.with_head(classifier, head)


MAX_BUFFER_RATE = 100  # frames per second of stamp time the enrolment buffer holds at most


class SkeletonBuffer:
    """The refined skeletons of the last `seconds` of stamp time (what enrolment may use).

    Also capped at `MAX_BUFFER_RATE` frames per second kept, so that densely stamped input (tiny
    stamp steps) cannot grow it without bound.
    """

    def __init__(self, seconds: float):
        """Keep frames whose stamp (int ns) lies within `seconds` of the newest."""
        if seconds <= 0:
            raise ValueError(f'the buffer must keep > 0 s, got {seconds}')
        self.seconds = float(seconds)
        self._keep_ns = seconds_to_ns(seconds)
        self._frames = deque(maxlen=max(2, int(np.ceil(seconds * MAX_BUFFER_RATE))))
        self._lock = threading.Lock()

    def __len__(self) -> int:
        """Return the number of buffered frames."""
        return len(self._frames)

    def push(self, stamp: int, joints: np.ndarray) -> None:
        """Add one frame stamped `stamp` (int ns); drop frames older than `seconds` before it."""
        with self._lock:
            self._frames.append((int(stamp), joints))
            while self._frames[0][0] < stamp - self._keep_ns:
                self._frames.popleft()

    def reset(self) -> None:
        """Forget every frame (the stream restarted)."""
        with self._lock:
            self._frames.clear()

    def span(self, start: int, end: int) -> Tuple[np.ndarray, np.ndarray]:
        """Return (F,) int ns stamps and (F, 25, 4) joints of the frames in [start, end] ns.

        Raises:
            ValueError: end before start, or the span is not inside the buffered time.
        """
        if end < start:
            raise ValueError(f'end {end / NS_PER_S:.3f} s is before start '
                             f'{start / NS_PER_S:.3f} s')
        with self._lock:
            frames = list(self._frames)
        if not frames:
            raise ValueError('no skeletons buffered yet')
        first, last = frames[0][0], frames[-1][0]
        if start < first - STAMP_SLACK_NS or end > last + STAMP_SLACK_NS:
            raise ValueError(f'span [{start / NS_PER_S:.3f}, {end / NS_PER_S:.3f}] s lies outside '
                             f'the buffer [{first / NS_PER_S:.3f}, {last / NS_PER_S:.3f}] s (it '
                             f'keeps {self.seconds:g} s)')
        inside = [(t, j) for t, j in frames if start <= t <= end]
        return (np.array([t for t, _ in inside], np.int64),
                np.array([j for _, j in inside], np.float32).reshape(-1, NUM_JOINTS, 4))


def span_windows(stamps: np.ndarray, joints: np.ndarray, window_duration: float,
                 min_frames: int, max_missing_fraction: float) -> List[tuple]:
    """Cut a span into example windows (`enrolment_windows`); a short span is one window.

    Raises:
        ValueError: too few frames, or no window passes the skip rules.
    """
    from avar_ros.core.vision.window import skip_reason
    if len(stamps) < max(min_frames, 2):
        raise ValueError(f'{len(stamps)} frames in the span, need at least {max(min_frames, 2)}')
    if stamps[-1] - stamps[0] < seconds_to_ns(window_duration):
        windows = [(stamps, joints)]
    else:
        windows = enrolment_windows(stamps, joints, window_duration, min_frames,
                                    max_missing_fraction)
    windows = [w for w in windows
               if not skip_reason(w[0], w[1], min_frames, max_missing_fraction)]
    if not windows:
        raise ValueError(f'no usable window in the span ({len(stamps)} frames, too many '
                         'undetected joints)')
    return windows


def enrol_span(classifier: OpenWorldClassifier, buffer: SkeletonBuffer, label: str, verb: str,
               start: int, end: int, min_frames: int = 8,
               max_missing_fraction: float = 0.7) -> Tuple[OpenWorldClassifier, int]:
    """Return a classifier with `label` added from the span [start, end] (int ns), and its windows.

    `classifier` itself is unchanged.

    Raises:
        ValueError: the reason the request is refused (label empty or existing, end before
        start, span outside the buffer, too few frames, no open-set head).
    """
    label = label.strip()
    if not label:
        raise ValueError('label is empty')
    if label in classifier.labels or label == UNKNOWN:
        raise ValueError(f'label {label!r} already exists (classes: {classifier.labels})')
    stamps, joints = buffer.span(start, end)
    windows = span_windows(stamps, joints, classifier.model.window_duration, min_frames,
                           max_missing_fraction)
    provenance = [f'vision_node buffer [{start}, {end}] ns, {len(stamps)} frames']
    return classifier.enrolled(label, verb.strip() or label, windows, provenance), len(windows)
