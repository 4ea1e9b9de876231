"""Reader of KIT Bimanual Actions (bimacs) takes: `body_pose/frame_<i>.json` plus ground truth.

Each frame file is a list of people (one in practice), each an object mapping BODY_25 joint labels
to `{"confidence", "label", "x", "y"}` in pixels (2D only). The ground truth of a take is
`{"right_hand": [f0, a0, f1, a1, ..., fN], "left_hand": [...]}`: frames f_k..f_(k+1)-1 show action
a_k (an id, or null between key frames); the last frame fN closes the final segment.
"""
import json
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from avar_ros.core.data.openpose import frame_number, natural_key
from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence
from avar_ros.core.skeleton.body25 import JOINT_INDEX, NUM_JOINTS

# Action ids of the bimacs ground truth (dataset documentation, "Action labels").
BIMACS_ACTIONS = ('idle', 'approach', 'retreat', 'lift', 'place', 'hold', 'pour', 'cut',
                  'hammer', 'saw', 'stir', 'screw', 'drink', 'wipe')


def read_bimacs_frame(path) -> np.ndarray:
    """Read one bimacs body_pose frame; return (S, 25, 4) float32 (x, y, 0, confidence), pixels.

    Raises:
        ValueError: the file is not a bimacs pose frame (the message names file and problem).
    """
    try:
        people = json.loads(Path(path).read_text())
        if isinstance(people, dict):
            people = [people]
        if not isinstance(people, list):
            raise TypeError('top level is not a list of people')
        out = np.zeros((len(people), NUM_JOINTS, 4), np.float32)
        for k, person in enumerate(people):
            known = [name for name in person if name in JOINT_INDEX]
            if not known:
                raise ValueError(f'person {k} names no BODY_25 joint (keys {sorted(person)[:5]})')
            for name in known:
                joint = person[name]
                values = [float(joint[key]) for key in ('x', 'y', 'confidence')]
                if not np.all(np.isfinite(values)):
                    raise ValueError(f'joint {name} holds non-finite values')
                if values[2] > 0:
                    out[k, JOINT_INDEX[name]] = (values[0], values[1], 0.0, values[2])
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f'{path}: not readable JSON ({err})') from None
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise ValueError(f'{path}: not a bimacs body_pose frame ({err})') from None
    return out


def read_ground_truth(path, hand: str = 'right_hand',
                      action_names: Union[Sequence[str], Dict[int, str]] = BIMACS_ACTIONS
                      ) -> np.ndarray:
    """Read a bimacs ground-truth file; return per-frame labels (NO_LABEL where null).

    Args:
        path: the take's ground-truth JSON.
        hand: 'right_hand' or 'left_hand'.
        action_names: id -> label (a sequence indexed by id, or a dict).

    Returns:
        (fN + 1,) str labels for frames 0..fN.

    Raises:
        ValueError: malformed file (names file and problem).
    """
    try:
        data = json.loads(Path(path).read_text())
        keys = data[hand]
        if len(keys) % 2 != 1 or len(keys) < 3:
            raise ValueError(f'{hand} must be [f0, a0, f1, ..., fN] (odd length >= 3), '
                             f'got {len(keys)} entries')
        frames = [int(f) for f in keys[0::2]]
        if any(b <= a for a, b in zip(frames, frames[1:])) or frames[0] < 0:
            raise ValueError(f'{hand} key frames are not increasing: {frames[:6]}...')
        names = dict(enumerate(action_names)) if not isinstance(action_names, dict) \
            else action_names
        labels = np.full(frames[-1] + 1, NO_LABEL, dtype=object)
        for k, action in enumerate(keys[1::2]):
            if action is not None:
                if int(action) not in names:
                    raise ValueError(f'unknown action id {action}')
                labels[frames[k]:frames[k + 1]] = names[int(action)]
        labels[frames[-1]] = labels[frames[-1] - 1]
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f'{path}: not readable JSON ({err})') from None
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f'{path}: not a bimacs ground truth ({err})') from None
    return labels.astype(str)


def read_bimacs_take(take, fps: float = 30.0, ground_truth=None, hand: str = 'right_hand',
                     action_names: Union[Sequence[str], Dict[int, str]] = BIMACS_ACTIONS,
                     activity: Optional[str] = None, strict: bool = False) -> SkeletonSequence:
    """Read a bimacs take (`<take>/body_pose/frame_<i>.json`) into a SkeletonSequence.

    Args:
        take: the take directory (or its body_pose directory).
        fps: frame rate (bimacs: 30, some recordings 15); frame i is stamped i / fps.
        ground_truth: the take's ground-truth JSON; default `<take>/ground_truth.json` if present.
        hand: which hand's actions label the frames.
        action_names: action id -> label.
        activity: label every frame with this activity instead (the thesis's per-recording
            classes, e.g. 'cut'); overrides the ground truth.
        strict: raise on the first malformed frame instead of skipping it.

    Returns:
        2D sequence in pixels; labels from `activity` or the ground truth (None if neither);
        malformed frames are left out and listed in `skipped`.

    Raises:
        ValueError: no frames, no readable frame, bad ground truth, or (strict) a bad frame.
    """
    take = Path(take)
    pose_dir = take / 'body_pose' if (take / 'body_pose').is_dir() else take
    files = sorted(pose_dir.glob('frame_*.json'), key=natural_key)
    if not files:
        raise ValueError(f'{pose_dir}: no frame_<i>.json files')
    if fps <= 0:
        raise ValueError(f'fps must be > 0, got {fps}')
    frames: List[np.ndarray] = []
    numbers: List[int] = []
    skipped: List[Tuple[str, str]] = []
    for path in files:
        try:
            frames.append(read_bimacs_frame(path))
            numbers.append(frame_number(path))
        except ValueError as err:
            if strict:
                raise
            skipped.append((str(path), str(err).split(': ', 1)[-1]))
    if not frames:
        raise ValueError(f'{pose_dir}: none of {len(files)} frames is readable '
                         f'(first problem: {skipped[0][1]})')
    labels = None
    if activity:
        labels = np.full(len(frames), activity)
    else:
        default = (take / 'ground_truth.json') if ground_truth is None else Path(ground_truth)
        if ground_truth is not None or default.is_file():
            truth = read_ground_truth(default, hand, action_names)
            labels = np.array([truth[n] if n < len(truth) else NO_LABEL for n in numbers])
    return SkeletonSequence(stamps=np.asarray(numbers, np.float64) / fps, frames=frames,
                            is_3d=False, labels=labels, source=f'bimacs {take}',
                            skipped=skipped)
