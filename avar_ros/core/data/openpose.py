"""Reader of OpenPose `--write_json` output: one JSON file per frame, every detected person.

Format (OpenPose doc/02_output.md): `{"version": 1.3, "people": [{"person_id": [-1],
"pose_keypoints_2d": [x, y, c, ...], "pose_keypoints_3d": [x, y, z, c, ...]}]}`; missing joints
are written as zeros. 2D keypoints are pixels; 3D keypoints are in the units of the camera
calibration (OpenPose's 3D module: millimetres), scaled to metres with `unit_scale`.
"""
import json
import re
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.data.sequence import SkeletonSequence
from avar_ros.core.skeleton.body25 import NUM_JOINTS


def natural_key(path: Path) -> Tuple:
    """Sort key that orders embedded numbers by value (frame_2 before frame_10)."""
    return tuple(int(part) if part.isdigit() else part
                 for part in re.split(r'(\d+)', Path(path).name))


def frame_number(path: Path) -> Optional[int]:
    """Return the last number in a file's stem (OpenPose: `<name>_000000000042_keypoints`)."""
    numbers = re.findall(r'\d+', Path(path).stem)
    return int(numbers[-1]) if numbers else None


def _keypoints(values, width: int, what: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 1 or array.size != NUM_JOINTS * width:
        raise ValueError(f'{what} has {array.size} values, expected {NUM_JOINTS * width} '
                         f'(BODY_25 x {width})')
    if not np.all(np.isfinite(array)):
        raise ValueError(f'{what} holds non-finite values')
    return array.reshape(NUM_JOINTS, width)


def read_openpose_frame(path, dimensions: str = '3d',
                        unit_scale: float = 1.0) -> Tuple[np.ndarray, np.ndarray]:
    """Read one OpenPose JSON frame.

    Args:
        path: the JSON file.
        dimensions: '3d' (pose_keypoints_3d, scaled by `unit_scale` to metres) or '2d' (pixels).
        unit_scale: factor from the file's 3D unit to metres (0.001 for millimetres).

    Returns:
        (S, 25, 4) float32 joints (x, y, z, confidence; z = 0 in 2D) and (S,) int32 person ids.

    Raises:
        ValueError: the file is not valid OpenPose output (the message names file and problem).
    """
    try:
        people = json.loads(Path(path).read_text())['people']
        if not isinstance(people, list):
            raise TypeError('"people" is not a list')
        joints, ids = [], []
        for k, person in enumerate(people):
            if dimensions == '3d':
                kp = _keypoints(person.get('pose_keypoints_3d'), 4,
                                f'people[{k}].pose_keypoints_3d')
                kp[:, :3] *= unit_scale
            else:
                kp2 = _keypoints(person.get('pose_keypoints_2d'), 3,
                                 f'people[{k}].pose_keypoints_2d')
                kp = np.zeros((NUM_JOINTS, 4))
                kp[:, [0, 1, 3]] = kp2
            kp[kp[:, 3] <= 0] = 0.0  # zeros = missing
            person_id = person.get('person_id', -1)
            ids.append(int(person_id[0] if isinstance(person_id, list) and person_id
                           else person_id if isinstance(person_id, int) else -1))
            joints.append(kp)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f'{path}: not readable JSON ({err})') from None
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f'{path}: not OpenPose BODY_25 output ({err})') from None
    return (np.asarray(joints, np.float32).reshape(-1, NUM_JOINTS, 4),
            np.asarray(ids, np.int32))


def _detect_dimensions(files: Sequence[Path]) -> str:
    """Return '3d' when the first frame with people carries 3D keypoints, else '2d'."""
    for path in files:
        try:
            people = json.loads(path.read_text()).get('people') or []
        except (OSError, UnicodeDecodeError, json.JSONDecodeError, AttributeError):
            continue
        if people and isinstance(people[0], dict):
            return '3d' if people[0].get('pose_keypoints_3d') else '2d'
    return '2d'


def read_stamps_file(path) -> np.ndarray:
    """Read frame stamps in seconds, one number per line (blank lines and '#' comments skipped).

    Raises:
        ValueError: a line is not a number.
    """
    stamps = []
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        line = line.split('#')[0].strip()
        if line:
            try:
                stamps.append(float(line))
            except ValueError:
                raise ValueError(f'{path}:{number}: not a stamp: {line!r}') from None
    return np.asarray(stamps, np.float64)


def read_openpose_dir(directory, fps: float = 30.0, stamps=None, dimensions: str = 'auto',
                      unit_scale: float = 1.0, strict: bool = False) -> SkeletonSequence:
    """Read an OpenPose `--write_json` directory into a SkeletonSequence.

    Args:
        directory: folder of `*.json` frames (natural order of their names).
        fps: frame rate; frame i is stamped (its number in the file name) / fps, so missing
            frame numbers leave gaps.
        stamps: optional per-file stamps (seconds): an array or a text file (one per line), in
            the order of the sorted files; overrides `fps`.
        dimensions: 'auto', '2d' or '3d'.
        unit_scale: factor from the 3D unit to metres.
        strict: raise on the first malformed file instead of skipping it.

    Returns:
        The sequence; malformed files are left out and listed in `skipped` with the reason.

    Raises:
        ValueError: no JSON files, no readable frame, bad arguments, or (strict) a bad file.
    """
    directory = Path(directory)
    files = sorted(directory.glob('*.json'), key=natural_key)
    if not files:
        raise ValueError(f'{directory}: no OpenPose *.json frames')
    if dimensions not in ('auto', '2d', '3d'):
        raise ValueError(f"dimensions must be 'auto', '2d' or '3d', got {dimensions!r}")
    if dimensions == 'auto':
        dimensions = _detect_dimensions(files)
    if stamps is not None:
        times = read_stamps_file(stamps) if isinstance(stamps, (str, Path)) else np.asarray(
            stamps, np.float64)
        if len(times) != len(files):
            raise ValueError(f'{len(times)} stamps for {len(files)} frames in {directory}')
    else:
        if fps <= 0:
            raise ValueError(f'fps must be > 0, got {fps}')
        numbers = [frame_number(f) for f in files]
        if None in numbers or len(set(numbers)) != len(numbers):
            numbers = list(range(len(files)))
        times = np.asarray(numbers, np.float64) / fps
    frames: List[np.ndarray] = []
    ids: List[np.ndarray] = []
    kept: List[float] = []
    skipped: List[Tuple[str, str]] = []
    for path, stamp in zip(files, times):
        try:
            joints, person_ids = read_openpose_frame(path, dimensions, unit_scale)
        except ValueError as err:
            if strict:
                raise
            skipped.append((str(path), str(err).split(': ', 1)[-1]))
            continue
        frames.append(joints)
        ids.append(person_ids)
        kept.append(stamp)
    if not frames:
        raise ValueError(f'{directory}: none of {len(files)} files is a readable OpenPose frame '
                         f'(first problem: {skipped[0][1]})')
    if np.any(np.diff(kept) <= 0):
        raise ValueError(f'{directory}: frame stamps are not increasing')
    return SkeletonSequence(stamps=np.asarray(kept), frames=frames, person_ids=ids,
                            is_3d=dimensions == '3d', source=f'openpose {directory}',
                            skipped=skipped)
