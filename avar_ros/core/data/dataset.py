"""On-disk training data: `<root>/manifest.json` plus `<root>/<label>/<name>.npz` sequences.

The manifest (JSON) holds the format version, the class list, and one entry per file with its
label, frame rate, source and whether it is synthetic. Each file is a `SkeletonSequence.save` npz,
labelled per frame. Real recordings (OpenPose JSON, bimacs takes) produce the same layout through
`avar data convert`, see docs/data.md.
"""
import json
import re
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence

MANIFEST = 'manifest.json'
DATASET_FORMAT = 'avar_dataset'
DATASET_VERSION = 1


def sequence_label(sequence: SkeletonSequence) -> str:
    """Return the one activity a labelled clip shows (its most frequent non-empty frame label).

    Raises:
        ValueError: the sequence has no frame labels.
    """
    if sequence.labels is None or not np.any(sequence.labels != NO_LABEL):
        raise ValueError(f'sequence {sequence.source!r} has no activity labels')
    names, counts = np.unique(sequence.labels[sequence.labels != NO_LABEL], return_counts=True)
    return str(names[np.argmax(counts)])


def frame_rate(sequence: SkeletonSequence) -> float:
    """Return the nominal frame rate (1 / median stamp step), 0 for fewer than two frames."""
    steps = np.diff(sequence.stamps)
    return float(1.0 / np.median(steps)) if len(steps) and np.median(steps) > 0 else 0.0


def split_segments(sequence: SkeletonSequence, min_frames: int = 2) -> List[SkeletonSequence]:
    """Cut a labelled recording into one clip per run of the same activity label.

    Frames labelled NO_LABEL (transitions) are left out; runs shorter than `min_frames` too.
    Utterances go with the clip they end in.
    """
    if sequence.labels is None:
        raise ValueError(f'sequence {sequence.source!r} has no labels to split by')
    labels = sequence.labels
    edges = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    clips = []
    for start, stop in zip(np.r_[0, edges], np.r_[edges, len(labels)]):
        if labels[start] == NO_LABEL or stop - start < min_frames:
            continue
        t0, t1 = sequence.stamps[start], sequence.stamps[stop - 1]
        clips.append(SkeletonSequence(
            stamps=sequence.stamps[start:stop], frames=sequence.frames[start:stop],
            person_ids=sequence.person_ids[start:stop], is_3d=sequence.is_3d,
            labels=labels[start:stop],
            utterances=[u for u in sequence.utterances if t0 <= u.end <= t1],
            source=f'{sequence.source} frames {start}-{stop - 1}'))
    return clips


def _safe(name: str) -> str:
    return re.sub(r'[^A-Za-z0-9_.-]+', '_', name).strip('._') or 'sequence'


def write_dataset(root, sequences: Sequence[SkeletonSequence],
                  names: Optional[Sequence[str]] = None,
                  classes: Optional[Sequence[str]] = None, append: bool = False) -> Path:
    """Write labelled clips as a dataset; return the manifest path.

    Args:
        root: directory to create or fill.
        sequences: clips, each labelled per frame with one activity.
        names: file stems, default `<label>_<index>`.
        classes: class list to record, default the sorted labels present.
        append: add to the dataset already at `root` instead of replacing its manifest.
    """
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    entries = read_manifest(root)['files'] if append and (root / MANIFEST).exists() else []
    taken = {e['file'] for e in entries}
    for index, sequence in enumerate(sequences):
        label = sequence_label(sequence)
        stem = _safe(names[index]) if names else f'{label}_{index:05d}'
        relative = Path(_safe(label)) / f'{stem}.npz'
        for k in range(1, 100000):
            if relative.as_posix() not in taken:
                break
            relative = Path(_safe(label)) / f'{stem}_{k}.npz'
        taken.add(relative.as_posix())
        (root / relative).parent.mkdir(exist_ok=True)
        sequence.save(root / relative)
        entries.append({'file': relative.as_posix(), 'label': label,
                        'fps': round(frame_rate(sequence), 3), 'frames': len(sequence),
                        'source': sequence.source,
                        'synthetic': sequence.source.startswith('synthetic')})
    labels = sorted({e['label'] for e in entries})
    manifest = {'format': DATASET_FORMAT, 'version': DATASET_VERSION,
                'classes': list(classes) if classes else labels, 'layout': 'BODY_25',
                'synthetic': bool(entries) and all(e['synthetic'] for e in entries),
                'files': entries}
    path = root / MANIFEST
    path.write_text(json.dumps(manifest, indent=1))
    return path


def read_manifest(root) -> dict:
    """Return the manifest of the dataset at `root`.

    Raises:
        ValueError: no or malformed manifest (the message names the file).
    """
    path = Path(root) / MANIFEST
    try:
        manifest = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f'{path}: not a readable dataset manifest ({err})') from None
    if manifest.get('format') != DATASET_FORMAT or manifest.get('version') != DATASET_VERSION:
        raise ValueError(f'{path}: expected {DATASET_FORMAT} version {DATASET_VERSION}, got '
                         f"{manifest.get('format')} version {manifest.get('version')}")
    if not isinstance(manifest.get('files'), list) or 'classes' not in manifest:
        raise ValueError(f"{path}: manifest lacks 'files' or 'classes'")
    return manifest


def load_dataset(root, labels: Optional[Sequence[str]] = None) -> List[SkeletonSequence]:
    """Load every sequence listed in the manifest (optionally only those with `labels`).

    Raises:
        ValueError: bad manifest, a listed file missing or unreadable, or a label mismatch.
    """
    root = Path(root)
    manifest = read_manifest(root)
    out = []
    for entry in manifest['files']:
        if labels is not None and entry.get('label') not in labels:
            continue
        sequence = SkeletonSequence.load(root / entry['file'])
        if sequence_label(sequence) != entry['label']:
            raise ValueError(f"{root / entry['file']}: labelled {sequence_label(sequence)!r} "
                             f"but the manifest says {entry['label']!r}")
        out.append(sequence)
    return out
