"""The one in-memory sequence type that every reader produces and every consumer takes."""
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

from avar_ros.core.skeleton.body25 import NUM_JOINTS

FORMAT_VERSION = 1
NO_LABEL = ''  # per-frame ground truth between activities


@dataclass
class Utterance:
    """One spoken line: times in seconds on the sequence's clock."""

    start: float
    end: float
    text: str
    label: Optional[str] = None  # activity the line names (ground truth), None if it names none
    confidence: float = 1.0


@dataclass
class SkeletonSequence:
    """A recording: every detection of every frame, with stamps, ground truth and speech.

    Attributes:
        stamps: (F,) float64, frame capture times in seconds.
        frames: F arrays of shape (S_i, 25, 4) float32, BODY_25 joints as (x, y, z, confidence);
            metres when `is_3d`, else pixels with z = 0. S_i may be 0 (nobody detected).
        person_ids: F int32 arrays of shape (S_i,), -1 when unknown.
        is_3d: whether coordinates are metric 3D.
        labels: (F,) str ground-truth activity per frame (NO_LABEL between activities), or None.
        utterances: spoken lines with their times.
        source: free text saying where the data came from (e.g. "synthetic seed=3").
        skipped: (input file, reason) for every input a reader could not use; not saved.
    """

    stamps: np.ndarray
    frames: List[np.ndarray]
    is_3d: bool
    person_ids: Optional[List[np.ndarray]] = None
    labels: Optional[np.ndarray] = None
    utterances: List[Utterance] = field(default_factory=list)
    source: str = ''
    skipped: List[Tuple[str, str]] = field(default_factory=list)

    def __post_init__(self):
        """Validate shapes and fill defaults."""
        self.stamps = np.asarray(self.stamps, dtype=np.float64)
        if len(self.frames) != len(self.stamps):
            raise ValueError(
                f'{len(self.frames)} frames but {len(self.stamps)} stamps')
        self.frames = [np.asarray(f, dtype=np.float32).reshape(-1, NUM_JOINTS, 4)
                       for f in self.frames]
        if self.person_ids is None:
            self.person_ids = [np.full(len(f), -1, np.int32) for f in self.frames]
        if self.labels is not None:
            self.labels = np.asarray(self.labels, dtype=str)
            if len(self.labels) != len(self.stamps):
                raise ValueError(
                    f'{len(self.labels)} labels but {len(self.stamps)} frames')

    def __len__(self) -> int:
        """Number of frames."""
        return len(self.stamps)

    @property
    def duration(self) -> float:
        """Seconds from the first to the last frame (0 for fewer than two frames)."""
        return float(self.stamps[-1] - self.stamps[0]) if len(self) > 1 else 0.0

    def padded(self):
        """Return (F, S_max, 25, 4) float32 zero-padded detections and (F,) int32 counts."""
        counts = np.array([len(f) for f in self.frames], dtype=np.int32)
        out = np.zeros((len(self), max(int(counts.max(initial=0)), 1), NUM_JOINTS, 4),
                       np.float32)
        ids = np.full(out.shape[:2], -1, np.int32)
        for i, (f, p) in enumerate(zip(self.frames, self.person_ids)):
            out[i, :len(f)] = f
            ids[i, :len(p)] = p
        return out, counts, ids

    def save(self, path) -> None:
        """Write the sequence as an .npz (plain arrays + a JSON header; no pickles)."""
        padded, counts, ids = self.padded()
        header = {
            'format': 'avar_sequence', 'version': FORMAT_VERSION, 'is_3d': self.is_3d,
            'source': self.source, 'layout': 'BODY_25',
            'utterances': [vars(u) for u in self.utterances],
        }
        arrays = dict(stamps=self.stamps, skeletons=padded, counts=counts, person_ids=ids,
                      header=np.array(json.dumps(header)))
        if self.labels is not None:
            arrays['labels'] = self.labels
        np.savez_compressed(Path(path), **arrays)

    @classmethod
    def load(cls, path) -> 'SkeletonSequence':
        """Read a sequence written by `save`.

        Raises:
            ValueError: the file is not a readable avar sequence (message names the file).
        """
        try:
            with np.load(Path(path), allow_pickle=False) as z:
                header = json.loads(str(z['header']))
                if header.get('format') != 'avar_sequence':
                    raise ValueError('not an avar_sequence file')
                if header.get('version') != FORMAT_VERSION:
                    raise ValueError(f"format version {header.get('version')}, "
                                     f'this package reads {FORMAT_VERSION}')
                counts = z['counts']
                skeletons = z['skeletons']
                ids = z['person_ids']
                labels = z['labels'] if 'labels' in z.files else None
                stamps = z['stamps']
        except ValueError as err:
            raise ValueError(f'{path}: {err}') from None
        except (OSError, KeyError, json.JSONDecodeError) as err:
            raise ValueError(f'{path}: not a readable avar sequence ({err})') from None
        return cls(
            stamps=stamps,
            frames=[skeletons[i, :c] for i, c in enumerate(counts)],
            person_ids=[ids[i, :c] for i, c in enumerate(counts)],
            is_3d=bool(header['is_3d']), labels=labels,
            utterances=[Utterance(**u) for u in header.get('utterances', [])],
            source=header.get('source', ''))
