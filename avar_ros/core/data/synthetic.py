"""Synthetic kitchen activities: seeded 3D BODY_25 clips and sessions as OpenPose outputs them.

Nothing here is recorded from people. A simulated person stands behind a table in front of a
head-mounted depth camera and performs one of the activities; the output is RAW pose-estimator
output in the camera's optical frame (x right, y down, z forward, metres): every detection of every
frame, sensor noise and depth outliers, undetected legs behind the table, hands occluded for
moments, ghost skeletons on objects, dropped frames and stamp jitter.

Each activity is a family of hand trajectories relative to the body (the class's cue is motion, not
place): body size, handedness, tempo, amplitude, table height, position and orientation vary per
clip, and Wipe and Mix are deliberately alike (thesis: fusion helps most there).
"""
from dataclasses import dataclass, replace
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from avar_ros.core.activities import load_activities
from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence, Utterance
from avar_ros.core.data.spoken_lines import neutral_line, spoken_line
from avar_ros.core.skeleton.body25 import JOINT_INDEX, NUM_JOINTS

J = JOINT_INDEX

# Rest pose in the body frame (right, up, forward) as fractions of body height; right side given,
# left side mirrored. Anthropometric ratios after Drillis & Contini (segment length / height).
_REST = {
    'Nose': (0.0, 0.915, 0.055), 'Neck': (0.0, 0.82, 0.0), 'RShoulder': (0.11, 0.81, 0.0),
    'MidHip': (0.0, 0.53, 0.0), 'RHip': (0.055, 0.53, 0.0), 'RKnee': (0.058, 0.285, 0.01),
    'RAnkle': (0.06, 0.04, -0.01), 'REye': (0.02, 0.935, 0.045), 'REar': (0.045, 0.925, 0.0),
    'RBigToe': (0.05, 0.005, 0.08), 'RSmallToe': (0.08, 0.005, 0.07), 'RHeel': (0.06, 0.0, -0.03),
}
UPPER_ARM, FOREARM = 0.172, 0.150  # of body height
HEAD = ('Nose', 'REye', 'LEye', 'REar', 'LEar')
# Hidden behind the table from a head-mounted camera: never detected.
BEHIND_TABLE = ('RKnee', 'RAnkle', 'LKnee', 'LAnkle', 'LBigToe', 'LSmallToe', 'LHeel',
                'RBigToe', 'RSmallToe', 'RHeel')
# Typical detection confidence of visible joints (OpenPose on a Kinect colour image).
_CONFIDENCE = {'Nose': 0.85, 'Neck': 0.85, 'RShoulder': 0.8, 'LShoulder': 0.8, 'RElbow': 0.72,
               'LElbow': 0.72, 'RWrist': 0.65, 'LWrist': 0.65, 'MidHip': 0.5, 'RHip': 0.45,
               'LHip': 0.45, 'REye': 0.8, 'LEye': 0.8, 'REar': 0.6, 'LEar': 0.6}


def _rest_pose() -> np.ndarray:
    """Return the (25, 3) rest pose in body-height units, built from the BODY_25 joint names."""
    pose = np.zeros((NUM_JOINTS, 3))
    for name, index in J.items():
        if name in _REST:
            pose[index] = _REST[name]
        elif name.startswith('L') and 'R' + name[1:] in _REST:
            r, u, f = _REST['R' + name[1:]]
            pose[index] = (-r, u, f)
    return pose


REST_POSE = _rest_pose()


@dataclass(frozen=True)
class Performer:
    """The simulated person and scene of one clip or session (metres, radians)."""

    height: float          # body height
    side: float            # +1 right-handed, -1 left-handed (sign of the dominant hand's side)
    table_height: float    # absolute table surface height
    table_distance: float  # forward distance of the table edge from the body plane
    position: Tuple[float, float]  # (lateral, depth) of the feet in the camera's level frame
    yaw: float             # rotation of the body about the vertical; 0 = facing the camera
    camera_height: float
    camera_pitch: float    # downward tilt
    noise: float           # std of lateral sensor noise at 2 m
    sway: float            # amplitude of idle body sway


def sample_performer(rng: np.random.Generator, handedness: Optional[str] = None,
                     height: Optional[float] = None, noise: Optional[float] = None) -> Performer:
    """Draw a person and scene; `handedness` 'right'/'left' and `height` (m) may be fixed."""
    if handedness not in (None, 'right', 'left'):
        raise ValueError(f"handedness must be 'right', 'left' or None, got {handedness!r}")
    side = rng.choice([1.0, 1.0, 1.0, 1.0, 1.0, -1.0])
    if handedness:
        side = 1.0 if handedness == 'right' else -1.0
    return Performer(
        height=float(height if height else rng.uniform(1.55, 1.95)), side=float(side),
        table_height=rng.uniform(0.82, 0.96), table_distance=rng.uniform(0.1, 0.22),
        position=(rng.uniform(-0.35, 0.35), rng.uniform(1.3, 2.3)), yaw=rng.uniform(-0.45, 0.45),
        camera_height=rng.uniform(1.6, 1.85), camera_pitch=rng.uniform(0.25, 0.5),
        noise=float(noise if noise is not None else rng.uniform(0.004, 0.012)),
        sway=rng.uniform(0.003, 0.015))


@dataclass
class Tracks:
    """Per-frame motion in the body frame (right, up, forward; metres, radians).

    Attributes:
        dominant, other: (T, 3) wrist targets of the dominant and the other hand.
        lean: (T,) forward lean of the trunk about the hips.
        twist: (T,) rotation of the shoulders about the vertical.
        head: (T,) downward pitch of the head about the neck.
        root: (T, 3) offset of the whole body (stepping along the table).
    """

    dominant: np.ndarray
    other: np.ndarray
    lean: np.ndarray
    twist: np.ndarray
    head: np.ndarray
    root: np.ndarray

    def at(self, index) -> 'Tracks':
        """Return the tracks at frame indices `index`."""
        return Tracks(**{k: v[index] for k, v in vars(self).items()})


def _phase(t: np.ndarray, freq: float, rng: np.random.Generator) -> np.ndarray:
    """Return a phase 2*pi*f*t with slowly wandering tempo (+-10 %) and a random offset."""
    wander = rng.uniform(0.04, 0.1) / (2 * np.pi * 0.15) * np.sin(
        2 * np.pi * rng.uniform(0.1, 0.2) * t + rng.uniform(0, 2 * np.pi))
    return 2 * np.pi * freq * (t + wander) + rng.uniform(0, 2 * np.pi)


def _wobble(t: np.ndarray, rng: np.random.Generator, scale: float) -> np.ndarray:
    """Return a smooth (T, 3) random drift of about `scale` metres (hand unsteadiness)."""
    out = np.zeros((len(t), 3))
    for axis in range(3):
        for freq in (0.3, 0.7):
            out[:, axis] += scale * rng.normal() * np.sin(
                2 * np.pi * freq * rng.uniform(0.7, 1.3) * t + rng.uniform(0, 2 * np.pi))
    return out


@dataclass(frozen=True)
class _Context:
    """What a motion model needs of the performer, with the clip's tempo and amplitude factors."""

    s: float       # dominant side sign
    height: float
    table: float   # table height
    reach: float   # forward distance of the table edge
    tempo: float
    amplitude: float


def _stack(*columns) -> np.ndarray:
    """Stack per-axis columns (arrays of shape (T,) or scalars) into a (T, 3) array."""
    return np.stack(np.broadcast_arrays(*[np.asarray(c, float) for c in columns]), axis=-1)


def _hold(t, point, rng, scale=0.006) -> np.ndarray:
    """Return (T, 3): a hand held still at `point` with a little unsteadiness."""
    return np.asarray(point, float) + _wobble(t, rng, scale)


def _other_hand_idle(t, c: _Context, rng) -> np.ndarray:
    """Return (T, 3) for the non-working hand: resting on the table or hanging at the side."""
    if rng.random() < 0.5:
        return _hold(t, (-c.s * rng.uniform(0.15, 0.3), c.table + 0.05, c.reach + 0.08), rng)
    return _hold(t, (-c.s * 0.2, 0.5 * c.height, 0.06), rng, 0.01)


def _sweep(t, c: _Context, rng) -> Tracks:
    """Broad low two-handed strokes of a broom to the sides, trunk leaning and turning."""
    phi = _phase(t, c.tempo * rng.uniform(0.55, 1.0), rng)
    stroke = c.amplitude * rng.uniform(0.2, 0.35) * np.sin(phi)
    arc = 0.06 * c.amplitude * np.cos(phi)
    top = _stack(c.s * 0.08 + 0.45 * stroke, np.full_like(t, 0.56 * c.height),
                 0.22 + 0.5 * arc)
    bottom = _stack(-c.s * 0.02 + stroke, np.full_like(t, 0.43 * c.height) + 0.03 * np.cos(phi),
                    0.38 + arc)
    lean = rng.uniform(0.3, 0.5) + 0.06 * np.cos(phi)
    return Tracks(top + _wobble(t, rng, 0.01), bottom + _wobble(t, rng, 0.01), lean,
                  0.25 * np.sin(phi), np.full_like(t, 0.6), np.zeros((len(t), 3)))


def _circles(t, centre, radius, freq, rng, strokes: bool) -> np.ndarray:
    """Planar circles (or side-to-side strokes with a little depth) around `centre`."""
    phi = _phase(t, freq, rng)
    if strokes:
        path = _stack(1.4 * radius * np.sin(phi), 0.004 * np.cos(2 * phi),
                      0.25 * radius * np.sin(2 * phi))
    else:
        ellipse = rng.uniform(0.7, 1.0)
        path = _stack(radius * np.cos(phi), 0.006 * np.sin(phi), ellipse * radius * np.sin(phi))
    return np.asarray(centre, float) + path + _wobble(t, rng, 0.004)


def _wipe(t, c: _Context, rng) -> Tracks:
    """One hand wiping the table top in planar circles or strokes; the other idle."""
    centre = (c.s * rng.uniform(0.05, 0.22), c.table + rng.uniform(0.04, 0.07),
              c.reach + rng.uniform(0.1, 0.25))
    hand = _circles(t, centre, c.amplitude * rng.uniform(0.07, 0.17),
                    c.tempo * rng.uniform(0.8, 1.7), rng, rng.random() < 0.4)
    return Tracks(hand, _other_hand_idle(t, c, rng), np.full_like(t, rng.uniform(0.15, 0.35)),
                  np.zeros_like(t), np.full_like(t, rng.uniform(0.4, 0.7)), np.zeros((len(t), 3)))


def _mix(t, c: _Context, rng) -> Tracks:
    """Like wiping, but in a bowl: smaller, faster, higher circles; the other hand holds it."""
    centre = np.array((c.s * rng.uniform(0.0, 0.14), c.table + rng.uniform(0.08, 0.15),
                       c.reach + rng.uniform(0.12, 0.25)))
    hand = _circles(t, centre, c.amplitude * rng.uniform(0.04, 0.1),
                    c.tempo * rng.uniform(1.2, 2.4), rng, rng.random() < 0.3)
    bowl = centre + (-c.s * rng.uniform(0.12, 0.17), -0.04, 0.0)
    shake = 0.3 * (hand - centre) * np.array([0.05, 0.0, 0.05])
    return Tracks(hand, _hold(t, bowl, rng, 0.004) + shake,
                  np.full_like(t, rng.uniform(0.1, 0.3)), np.zeros_like(t),
                  np.full_like(t, rng.uniform(0.4, 0.7)), np.zeros((len(t), 3)))


def _stir(t, c: _Context, rng) -> Tracks:
    """Small slow horizontal circles of one hand above a pot; the other holds the pot or idles."""
    centre = np.array((c.s * rng.uniform(-0.05, 0.15), c.table + rng.uniform(0.18, 0.3),
                       c.reach + rng.uniform(0.1, 0.25)))
    hand = _circles(t, centre, c.amplitude * rng.uniform(0.03, 0.07),
                    c.tempo * rng.uniform(0.6, 1.4), rng, False)
    other = (_hold(t, centre + (-c.s * 0.2, -0.13, 0.0), rng) if rng.random() < 0.5
             else _other_hand_idle(t, c, rng))
    return Tracks(hand, other, np.full_like(t, rng.uniform(0.05, 0.2)), np.zeros_like(t),
                  np.full_like(t, rng.uniform(0.3, 0.6)), np.zeros((len(t), 3)))


def _cut(t, c: _Context, rng) -> Tracks:
    """Fast vertical up-down of the dominant hand moving along the food the other hand holds."""
    phi = _phase(t, c.tempo * rng.uniform(1.6, 3.4), rng)
    lift = c.amplitude * rng.uniform(0.03, 0.08)
    board = np.array((c.s * rng.uniform(0.05, 0.15), c.table + 0.06,
                      c.reach + rng.uniform(0.1, 0.2)))
    along = 0.05 * ((t * rng.uniform(0.15, 0.3) + rng.random()) % 1.0)  # working toward the hold
    knife = board + _stack(-c.s * along, lift * np.abs(np.sin(phi / 2)), 0.005 * np.sin(phi))
    hold = board + (-c.s * rng.uniform(0.09, 0.14), -0.01, 0.0)
    other = _hold(t, hold, rng, 0.003) + _stack(-c.s * along, np.zeros_like(t), np.zeros_like(t))
    return Tracks(knife + _wobble(t, rng, 0.003), other, np.full_like(t, rng.uniform(0.15, 0.3)),
                  np.zeros_like(t), np.full_like(t, rng.uniform(0.5, 0.8)), np.zeros((len(t), 3)))


def _roll(t, c: _Context, rng) -> Tracks:
    """Both hands side by side pushing a rolling pin forward and back; the trunk follows."""
    phi = _phase(t, c.tempo * rng.uniform(0.5, 1.1), rng)
    centre = np.array((c.s * rng.uniform(-0.05, 0.08), c.table + 0.07,
                       c.reach + rng.uniform(0.12, 0.2)))
    push = c.amplitude * rng.uniform(0.08, 0.15) * np.sin(phi)
    half = rng.uniform(0.12, 0.18)
    lag = rng.uniform(-0.2, 0.2)
    path = _stack(np.zeros_like(t), -0.012 * np.sin(phi), push)
    lagged = _stack(np.zeros_like(t), -0.012 * np.sin(phi + lag), push * np.cos(lag))
    dominant = centre + (c.s * half, 0, 0) + path + _wobble(t, rng, 0.004)
    other = centre + (-c.s * half, 0, 0) + lagged + _wobble(t, rng, 0.004)
    lean = rng.uniform(0.2, 0.35) + 0.6 * push
    return Tracks(dominant, other, lean, np.zeros_like(t), np.full_like(t, rng.uniform(0.4, 0.7)),
                  np.zeros((len(t), 3)))


def _peel(t, c: _Context, rng) -> Tracks:
    """Small repeated strokes of the dominant hand toward the object the other hand holds up."""
    phi = _phase(t, c.tempo * rng.uniform(0.8, 1.8), rng)
    held = np.array((-c.s * rng.uniform(0.02, 0.1), c.table + rng.uniform(0.12, 0.3),
                     c.reach + rng.uniform(0.05, 0.15)))
    turn = _stack(0.01 * np.cos(0.4 * np.pi * t), 0.01 * np.sin(0.4 * np.pi * t),
                  np.zeros_like(t))
    other = held + turn + _wobble(t, rng, 0.003)
    stroke = (phi / (2 * np.pi)) % 1.0
    toward = np.where(stroke < 0.6, stroke / 0.6, (1.0 - stroke) / 0.4)  # slow stroke, fast return
    length = c.amplitude * rng.uniform(0.04, 0.08)
    dominant = held + _stack(c.s * (0.1 - length * toward), 0.025 - 0.02 * toward,
                             0.02 * np.ones_like(t)) + _wobble(t, rng, 0.003)
    return Tracks(dominant, other, np.full_like(t, rng.uniform(0.1, 0.25)), np.zeros_like(t),
                  np.full_like(t, rng.uniform(0.5, 0.8)), np.zeros((len(t), 3)))


MOTIONS: Dict[str, Callable[[np.ndarray, _Context, np.random.Generator], Tracks]] = {
    'sweep': _sweep, 'wipe': _wipe, 'cut': _cut, 'stir': _stir, 'roll': _roll, 'mix': _mix,
    'peel': _peel,
}


# Motions that are none of the kitchen activities (open-set rejection, enrolment of new classes).
# The person stands in the same scene; the hands leave the table or the whole body moves.


def _hanging(t, c: _Context, rng, side: float) -> np.ndarray:
    """Return (T, 3): the hand of `side` (+1 right, -1 left) hanging beside the hip."""
    return _hold(t, (side * rng.uniform(0.18, 0.23), 0.5 * c.height, rng.uniform(0.0, 0.08)),
                 rng, 0.008)


def _still(t, value) -> np.ndarray:
    return np.full_like(t, value)


def _visits(t, rng, rate: float, hold: Tuple[float, float]) -> np.ndarray:
    """Return (T,) in [0, 1]: smooth excursions (go, hold, return) started at random times."""
    out = np.zeros_like(t)
    start = t[0] + rng.uniform(0.0, 0.6)
    while start < t[-1]:
        go, stay = rng.uniform(0.4, 0.8), rng.uniform(*hold)
        w = np.clip(np.minimum((t - start) / go, (start + 2 * go + stay - t) / go), 0.0, 1.0)
        out = np.maximum(out, w * w * (3 - 2 * w))
        start += 2 * go + stay + rng.exponential(1.0 / rate)
    return out


def _idle(t, c: _Context, rng) -> Tracks:
    """Standing still, hands hanging or arms crossed, looking around."""
    if rng.random() < 0.35:  # arms crossed in front of the chest
        chest = 0.7 * c.height
        dominant = _hold(t, (-c.s * 0.08, chest, 0.14), rng, 0.004)
        other = _hold(t, (c.s * 0.08, chest - 0.03, 0.12), rng, 0.004)
    else:
        dominant, other = _hanging(t, c, rng, c.s), _hanging(t, c, rng, -c.s)
    look = 0.3 * np.sin(2 * np.pi * rng.uniform(0.05, 0.2) * t + rng.uniform(0, 2 * np.pi))
    return Tracks(dominant, other, _still(t, rng.uniform(-0.03, 0.06)), look,
                  _still(t, rng.uniform(0.0, 0.3)), np.zeros((len(t), 3)))


def _walk_past(t, c: _Context, rng) -> Tracks:
    """Walking along the table past the camera, arms swinging in counter-phase."""
    speed = rng.choice([-1.0, 1.0]) * rng.uniform(0.4, 0.9) * c.tempo
    phi = _phase(t, rng.uniform(0.8, 1.0) * abs(speed) / 0.7, rng)
    swing = c.amplitude * rng.uniform(0.1, 0.2) * np.sin(phi)
    dominant = _stack(c.s * 0.2, 0.5 * c.height + 0.3 * np.abs(swing), swing)
    other = _stack(-c.s * 0.2, 0.5 * c.height + 0.3 * np.abs(swing), -swing)
    x = speed * (t - t.mean())
    root = _stack(x, 0.015 * np.cos(2 * phi), np.zeros_like(t))
    return Tracks(dominant + _wobble(t, rng, 0.01), other + _wobble(t, rng, 0.01),
                  _still(t, rng.uniform(0.0, 0.08)), 0.08 * np.sin(phi), _still(t, 0.1), root)


def _reach_shelf(t, c: _Context, rng) -> Tracks:
    """Reaching up to a shelf above the table, taking or putting something, and back."""
    shelf = np.array((c.s * rng.uniform(0.1, 0.35), c.height * rng.uniform(1.0, 1.15),
                      rng.uniform(0.2, 0.4)))
    w = _visits(t, rng, 0.5, (0.3, 1.2))[:, None]
    rest = np.array((c.s * 0.2, 0.5 * c.height, 0.05))
    dominant = (1 - w) * rest + w * shelf + _wobble(t, rng, 0.006)
    return Tracks(dominant, _hanging(t, c, rng, -c.s), -0.1 * w[:, 0], 0.15 * c.s * w[:, 0],
                  -0.4 * w[:, 0], np.zeros((len(t), 3)))


def _drink(t, c: _Context, rng) -> Tracks:
    """Lifting a cup from the table to the mouth, head tilted back, and putting it down."""
    cup = np.array((c.s * rng.uniform(0.1, 0.25), c.table + 0.1, c.reach + 0.1))
    mouth = np.array((c.s * 0.03, 0.9 * c.height, 0.12))
    w = _visits(t, rng, 0.4, (0.8, 2.0))[:, None]
    dominant = (1 - w) * cup + w * mouth + _wobble(t, rng, 0.004)
    return Tracks(dominant, _other_hand_idle(t, c, rng), _still(t, 0.05), np.zeros_like(t),
                  0.3 - 0.6 * w[:, 0], np.zeros((len(t), 3)))


def _wave(t, c: _Context, rng) -> Tracks:
    """Waving to someone: the hand raised beside the head, swinging from side to side."""
    phi = _phase(t, c.tempo * rng.uniform(1.5, 3.0), rng)
    raised = np.array((c.s * rng.uniform(0.25, 0.35), c.height * rng.uniform(0.9, 1.05),
                       rng.uniform(0.05, 0.2)))
    hand = raised + _stack(c.s * c.amplitude * rng.uniform(0.07, 0.14) * np.sin(phi),
                           0.02 * np.cos(2 * phi), np.zeros_like(t))
    return Tracks(hand, _hanging(t, c, rng, -c.s), _still(t, 0.0), np.zeros_like(t),
                  _still(t, -0.1), np.zeros((len(t), 3)))


def _gesture(t, c: _Context, rng) -> Tracks:
    """Gesturing while talking: both hands in front of the chest moving irregularly."""
    hands = []
    for side in (c.s, -c.s):
        base = np.array((side * rng.uniform(0.1, 0.2), c.height * rng.uniform(0.6, 0.7),
                         rng.uniform(0.2, 0.3)))
        hands.append(base + c.amplitude * rng.uniform(2.0, 4.0) * _wobble(t * 3.0, rng, 0.02))
    nod = 0.1 * np.sin(2 * np.pi * rng.uniform(0.3, 0.8) * t)
    return Tracks(hands[0], hands[1], _still(t, rng.uniform(0.0, 0.1)),
                  0.1 * np.sin(2 * np.pi * 0.2 * t), 0.1 + nod, np.zeros((len(t), 3)))


def _crouch(t, c: _Context, rng) -> Tracks:
    """Crouching down behind the table (picking something up) and standing up again."""
    w = _visits(t, rng, 0.4, (0.5, 1.5))
    depth = rng.uniform(0.3, 0.5) * c.height
    root = _stack(np.zeros_like(t), -depth * w, np.zeros_like(t))
    low = np.array((c.s * 0.2, 0.3 * c.height, 0.3))
    rest = np.array((c.s * 0.2, 0.5 * c.height, 0.05))
    dominant = (1 - w[:, None]) * rest + w[:, None] * low + _wobble(t, rng, 0.006)
    return Tracks(dominant, _hanging(t, c, rng, -c.s) - root * 0.3, 0.5 * w, np.zeros_like(t),
                  0.3 + 0.3 * w, root)


def _phone(t, c: _Context, rng) -> Tracks:
    """Talking on the phone: one hand held at the ear, the other hanging or gesturing."""
    ear = np.array((c.s * 0.09, 0.92 * c.height, rng.uniform(-0.02, 0.04)))
    return Tracks(_hold(t, ear, rng, 0.004), _hanging(t, c, rng, -c.s), _still(t, 0.02),
                  0.2 * np.sin(2 * np.pi * rng.uniform(0.05, 0.15) * t), _still(t, 0.2),
                  np.zeros((len(t), 3)))


def _clap(t, c: _Context, rng) -> Tracks:
    """Clapping: both hands meet in front of the chest at a steady beat."""
    phi = _phase(t, c.tempo * rng.uniform(1.5, 3.0), rng)
    centre = np.array((0.0, c.height * rng.uniform(0.62, 0.72), rng.uniform(0.25, 0.35)))
    apart = 0.02 + c.amplitude * rng.uniform(0.08, 0.14) * (1 + np.cos(phi)) / 2
    return Tracks(centre + _stack(c.s * apart, 0, 0), centre + _stack(-c.s * apart, 0, 0),
                  _still(t, 0.0), np.zeros_like(t), _still(t, 0.1), np.zeros((len(t), 3)))


def _stretch(t, c: _Context, rng) -> Tracks:
    """Stretching: both arms raised slowly above the head, held, lowered."""
    w = _visits(t, rng, 0.3, (0.5, 1.5))[:, None]
    hands = []
    for side in (c.s, -c.s):
        up = np.array((side * rng.uniform(0.1, 0.25), 1.2 * c.height, rng.uniform(0.0, 0.1)))
        down = np.array((side * 0.2, 0.5 * c.height, 0.05))
        hands.append((1 - w) * down + w * up + _wobble(t, rng, 0.005))
    return Tracks(hands[0], hands[1], -0.1 * w[:, 0], np.zeros_like(t), -0.3 * w[:, 0],
                  np.zeros((len(t), 3)))


def _point(t, c: _Context, rng) -> Tracks:
    """Pointing at something across the room with an outstretched arm."""
    target = np.array((c.s * rng.uniform(0.2, 0.5), c.height * rng.uniform(0.75, 0.9),
                       rng.uniform(0.35, 0.5)))
    w = _visits(t, rng, 0.4, (1.0, 2.5))[:, None]
    rest = np.array((c.s * 0.2, 0.5 * c.height, 0.05))
    return Tracks((1 - w) * rest + w * target + _wobble(t, rng, 0.005),
                  _hanging(t, c, rng, -c.s), _still(t, 0.0), 0.2 * c.s * w[:, 0],
                  _still(t, 0.0), np.zeros((len(t), 3)))


OTHER_MOTIONS: Dict[str, Callable[[np.ndarray, _Context, np.random.Generator], Tracks]] = {
    'idle': _idle, 'walk_past': _walk_past, 'reach_shelf': _reach_shelf, 'drink': _drink,
    'wave': _wave, 'gesture': _gesture, 'crouch': _crouch, 'phone': _phone, 'clap': _clap,
    'stretch': _stretch, 'point': _point,
}
# Non-kitchen types that calibrate the open-set threshold; the others are held out to test it.
UNKNOWN_FIT_TYPES = ('idle', 'reach_shelf', 'wave', 'phone', 'clap')
UNKNOWN_TEST_TYPES = ('walk_past', 'drink', 'gesture', 'crouch', 'stretch', 'point')


def _motion(label: str, t: np.ndarray, performer: Performer, rng: np.random.Generator,
            tempo: Optional[float] = None, amplitude: Optional[float] = None) -> Tracks:
    models = {**MOTIONS, **OTHER_MOTIONS}
    if label not in models:
        raise ValueError(f'no synthetic motion model for activity {label!r}; '
                         f'known: {sorted(models)}')
    context = _Context(
        s=performer.side, height=performer.height, table=performer.table_height,
        reach=performer.table_distance,
        tempo=float(tempo if tempo else rng.uniform(0.8, 1.25)),
        amplitude=float(amplitude if amplitude else rng.uniform(0.75, 1.3)))
    return models[label](t, context, rng)


def _rest_tracks(t: np.ndarray, performer: Performer, rng: np.random.Generator) -> Tracks:
    """Standing at the table with both hands resting on it."""
    p = performer
    dominant = _hold(t, (p.side * 0.18, p.table_height + 0.05, p.table_distance + 0.08), rng)
    other = _hold(t, (-p.side * 0.18, p.table_height + 0.05, p.table_distance + 0.08), rng)
    return Tracks(dominant, other, np.full_like(t, 0.12), np.zeros_like(t),
                  np.full_like(t, 0.3), np.zeros((len(t), 3)))


def _rotation(axis: int, angle: np.ndarray) -> np.ndarray:
    """Return (T, 3, 3) rotations about body axis 0 (right) or 1 (up) by `angle` (T,)."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (3, 3))
    if axis == 0:  # forward lean: up tilts toward forward
        out[:, 0, 0] = 1
        out[:, 1, 1], out[:, 1, 2], out[:, 2, 1], out[:, 2, 2] = c, -s, s, c
    else:          # twist: right turns toward forward
        out[:, 1, 1] = 1
        out[:, 0, 0], out[:, 0, 2], out[:, 2, 0], out[:, 2, 2] = c, -s, s, c
    return out


def _elbow(shoulder, wrist, upper, fore, pole) -> Tuple[np.ndarray, np.ndarray]:
    """Two-bone inverse kinematics: return (elbow, reachable wrist), shapes (T, 3).

    The elbow lies in the plane of shoulder, wrist and `pole` (the direction it points to).
    """
    offset = wrist - shoulder
    dist = np.linalg.norm(offset, axis=1, keepdims=True)
    unit = offset / np.maximum(dist, 1e-9)
    dist = np.clip(dist, abs(upper - fore) + 1e-3, 0.995 * (upper + fore))
    wrist = shoulder + unit * dist
    along = (upper ** 2 - fore ** 2 + dist ** 2) / (2 * dist)
    across = np.sqrt(np.maximum(upper ** 2 - along ** 2, 0.0))
    bend = pole - np.sum(pole * unit, axis=1, keepdims=True) * unit
    bend /= np.maximum(np.linalg.norm(bend, axis=1, keepdims=True), 1e-9)
    return shoulder + along * unit + across * bend, wrist


def body_joints(tracks: Tracks, performer: Performer, t: np.ndarray,
                rng: np.random.Generator) -> np.ndarray:
    """Pose the body: return (T, 25, 3) joint positions in the body frame (metres)."""
    h = performer.height
    joints = np.repeat(REST_POSE[None] * h, len(t), axis=0)
    hip = joints[:, J['MidHip']].copy()
    upper = [J[n] for n in ('Neck', 'RShoulder', 'LShoulder') + HEAD]
    head = [J[n] for n in HEAD]
    neck = joints[:, J['Neck']].copy()
    joints[:, head] = neck[:, None] + np.einsum(
        'tij,tkj->tki', _rotation(0, tracks.head), joints[:, head] - neck[:, None])
    rotation = _rotation(0, tracks.lean) @ _rotation(1, tracks.twist)
    joints[:, upper] = hip[:, None] + np.einsum('tij,tkj->tki', rotation,
                                                joints[:, upper] - hip[:, None])
    for side, (shoulder, elbow, wrist) in ((1.0, ('RShoulder', 'RElbow', 'RWrist')),
                                           (-1.0, ('LShoulder', 'LElbow', 'LWrist'))):
        target = tracks.dominant if side == performer.side else tracks.other
        pole = np.broadcast_to((side * 0.3, -1.0, -0.5), target.shape)
        joints[:, J[elbow]], joints[:, J[wrist]] = _elbow(
            joints[:, J[shoulder]], target, UPPER_ARM * h, FOREARM * h, pole)
    sway = performer.sway * np.sin(2 * np.pi * 0.2 * t + rng.uniform(0, 2 * np.pi))
    return joints + tracks.root[:, None] + np.stack(
        [sway, np.zeros_like(t), 0.5 * sway], axis=-1)[:, None]


def to_camera(body: np.ndarray, performer: Performer) -> np.ndarray:
    """Map body-frame points (..., 3) to the camera optical frame (x right, y down, z forward)."""
    p = performer
    right = np.array([-np.cos(p.yaw), 0.0, -np.sin(p.yaw)])  # the person faces the camera
    forward = np.array([np.sin(p.yaw), 0.0, -np.cos(p.yaw)])
    level = (np.array([p.position[0], 0.0, p.position[1]]) + body[..., :1] * right
             + body[..., 1:2] * np.array([0.0, 1.0, 0.0]) + body[..., 2:3] * forward)
    rel = level - np.array([0.0, p.camera_height, 0.0])
    c, s = np.cos(p.camera_pitch), np.sin(p.camera_pitch)
    return np.stack([rel[..., 0], -rel[..., 1] * c - rel[..., 2] * s,
                     -rel[..., 1] * s + rel[..., 2] * c], axis=-1)


def _detections(points: np.ndarray, t: np.ndarray, performer: Performer,
                rng: np.random.Generator, occlusions: bool) -> np.ndarray:
    """Apply the sensor model to (T, 25, 3) camera points; return (T, 25, 4) with confidences."""
    n = len(t)
    scale = np.maximum(points[..., 2:3], 0.3) / 2.0  # relative to 2 m
    # lateral noise grows with depth, depth noise with its square (structured-light sensors)
    sigma = performer.noise * np.concatenate([scale, scale, 2.5 * scale ** 2], axis=-1)
    jitter = np.zeros_like(points)
    white = rng.normal(size=points.shape)
    for i in range(n):  # AR(1) jitter: pose estimates wander, not only flicker
        jitter[i] = (0.7 * jitter[i - 1] if i else 0.0) + 0.7 * white[i]
    noisy = points + sigma * jitter
    speed = np.zeros(points.shape[:2])
    speed[1:] = (np.linalg.norm(np.diff(points, axis=0), axis=2)
                 / np.maximum(np.diff(t), 1e-3)[:, None])
    base = np.zeros(NUM_JOINTS)
    for name, value in _CONFIDENCE.items():
        base[J[name]] = value
    conf = base + rng.normal(0, 0.06, (n, NUM_JOINTS)) - 0.08 * np.minimum(speed, 2.0)
    conf = np.clip(conf, 0.25, 0.97)
    detected = (base > 0) & (rng.random((n, NUM_JOINTS)) > 0.01)
    hips = [J[n] for n in ('MidHip', 'RHip', 'LHip')]
    detected[:, hips] &= rng.random((n, 1)) > rng.uniform(0.0, 0.4)  # table edge hides hips
    if occlusions:
        for _ in range(rng.poisson(0.4 * (t[-1] - t[0] + 1e-9))):
            wrist = J[rng.choice(['RWrist', 'LWrist'])]
            start = rng.integers(n)
            stop = start + int(rng.uniform(0.15, 0.8) * len(t) / max(t[-1] - t[0], 1e-3))
            detected[start:stop, wrist] = False
            if rng.random() < 0.4:
                detected[start:stop, wrist - 1] = False  # the elbow too
    outliers = detected & (rng.random((n, NUM_JOINTS)) < 0.003)  # depth hits the background
    noisy[outliers] *= (1.0 + rng.uniform(0.15, 0.5, (outliers.sum(), 1)))
    conf[outliers] = rng.uniform(0.25, 0.4, outliers.sum())
    out = np.concatenate([noisy, conf[..., None]], axis=-1).astype(np.float32)
    out[~detected] = 0.0
    return out


def _ghost_tracks(n: int, performer: Performer, rng: np.random.Generator,
                  count: Optional[int]) -> List[np.ndarray]:
    """Return per ghost a (T, 25, 4) array: a few joints on an object, some very unsure."""
    count = int(rng.choice([0, 1, 1, 2])) if count is None else count
    ghosts = []
    for _ in range(count):
        anchor = np.array([rng.uniform(-1.2, 1.2), rng.uniform(0.6, 1.3), rng.uniform(0.2, 1.0)])
        anchor[0] += np.sign(anchor[0]) * 0.4  # off to a side of the person, on a shelf or chair
        scale = rng.uniform(0.2, 0.6)
        joints = rng.choice(NUM_JOINTS, size=int(rng.integers(3, 10)), replace=False)
        body = anchor + scale * (REST_POSE[joints] - REST_POSE[J['Neck']])
        level = replace(performer, yaw=0.0, position=(0.0, performer.position[1]))
        points = to_camera(body, level)
        conf = rng.uniform(0.2, 0.6, len(joints))
        conf[rng.choice(len(joints), size=max(1, len(joints) // 3), replace=False)] = \
            rng.uniform(0.03, 0.15)
        on = np.zeros(n, bool)
        state = rng.random() < 0.5
        for i in range(n):  # seen in bursts
            state = rng.random() > (0.05 if state else 0.97)
            on[i] = state
        ghost = np.zeros((n, NUM_JOINTS, 4), np.float32)
        ghost[:, joints, :3] = points + rng.normal(0, 0.02, (n, len(joints), 3))
        ghost[:, joints, 3] = np.clip(conf + rng.normal(0, 0.03, (n, len(joints))), 0.01, 0.7)
        ghost[~on] = 0.0
        ghosts.append(ghost)
    return ghosts


def _kept_frames(n: int, rng: np.random.Generator, drop_rate: Optional[float]) -> np.ndarray:
    """Return indices of frames that survive random drops and short bursts of lost frames."""
    rate = rng.uniform(0.0, 0.04) if drop_rate is None else drop_rate
    keep = rng.random(n) >= rate
    for _ in range(rng.poisson(n / 300)):
        start = rng.integers(n)
        keep[start:start + rng.integers(2, 9)] = False
    keep[0] = True
    return np.flatnonzero(keep)


def _render(tracks: Tracks, t: np.ndarray, performer: Performer, rng: np.random.Generator,
            labels: np.ndarray, source: str, utterances=(), ghosts: Optional[int] = None,
            drop_rate: Optional[float] = None, occlusions: bool = True) -> SkeletonSequence:
    """Turn body motion into a raw pose-estimator recording."""
    person = _detections(to_camera(body_joints(tracks, performer, t, rng), performer), t,
                         performer, rng, occlusions)
    person[:, [J[n] for n in BEHIND_TABLE]] = 0.0
    ghost_tracks = _ghost_tracks(len(t), performer, rng, ghosts)
    missed = rng.random(len(t)) < 0.005  # the estimator loses the person for a frame
    kept = _kept_frames(len(t), rng, drop_rate)
    frames = []
    for i in kept:
        skeletons = ([] if missed[i] else [person[i]]) + [
            g[i] for g in ghost_tracks if g[i, :, 3].any()]
        order = rng.permutation(len(skeletons))  # OpenPose's order is not the person's
        frames.append(np.array([skeletons[k] for k in order], np.float32).reshape(
            -1, NUM_JOINTS, 4))
    stamps = t[kept] + rng.normal(0, 0.001, len(kept))
    stamps = np.maximum.accumulate(stamps + np.arange(len(kept)) * 1e-6)
    return SkeletonSequence(stamps=stamps, frames=frames, is_3d=True, labels=labels[kept],
                            utterances=list(utterances), source=source)


def generate_clip(label: str, seed: int, fps: float = 30.0, duration: float = 4.0,
                  **options) -> SkeletonSequence:
    """Generate one synthetic clip of `label` as raw 3D BODY_25 pose-estimator output.

    Args:
        label: activity label (one of MOTIONS), or a non-kitchen motion (one of OTHER_MOTIONS).
        seed: seed of `np.random.default_rng`; the same arguments give the same clip.
        fps: camera frame rate (frames are then dropped at random).
        duration: seconds.
        options: handedness ('right'/'left'), height (m), noise (m at 2 m depth), tempo and
            amplitude (factors, ~1), ghosts (count), drop_rate (0..1), occlusions (bool), start (s,
            stamp of the first frame).

    Returns:
        A SkeletonSequence in metres, camera frame; labels = `label` on every frame.

    Raises:
        ValueError: unknown label or option.
    """
    known = {'handedness', 'height', 'noise', 'tempo', 'amplitude', 'ghosts', 'drop_rate',
             'occlusions', 'start'}
    if set(options) - known:
        raise ValueError(f'unknown options {sorted(set(options) - known)}; known: {sorted(known)}')
    if fps <= 0 or duration <= 0:
        raise ValueError(f'fps and duration must be > 0, got {fps}, {duration}')
    rng = np.random.default_rng(seed)
    performer = sample_performer(rng, options.get('handedness'), options.get('height'),
                                 options.get('noise'))
    t = np.arange(int(round(duration * fps))) / fps
    tracks = _motion(label, t, performer, rng, options.get('tempo'), options.get('amplitude'))
    sequence = _render(tracks, t, performer, rng, np.full(len(t), label),
                       f'synthetic clip label={label} seed={seed} fps={fps:g}',
                       ghosts=options.get('ghosts'), drop_rate=options.get('drop_rate'),
                       occlusions=options.get('occlusions', True))
    sequence.stamps += float(options.get('start', 0.0))
    return sequence


def _blend(a: Tracks, b: Tracks, w: np.ndarray) -> Tracks:
    """Smoothly move from the last state of `a` to the first of `b`, hands lifted on the way."""
    w = w * w * (3 - 2 * w)  # smoothstep
    out = {}
    for key, start in vars(a.at(-1)).items():
        end = getattr(b.at(0), key)
        ww = w.reshape((-1,) + (1,) * np.ndim(start))
        out[key] = (1 - ww) * start + ww * end
    lift = 0.08 * np.sin(np.pi * w)[:, None] * np.array([0.0, 1.0, 0.0])
    out['dominant'] = out['dominant'] + lift
    out['other'] = out['other'] + lift
    return Tracks(**out)


def _concat(parts: Sequence[Tracks]) -> Tracks:
    return Tracks(**{k: np.concatenate([getattr(p, k) for p in parts])
                     for k in vars(parts[0])})


def generate_session(seed: int, activities: Optional[Sequence[str]] = None, fps: float = 30.0,
                     segment_duration: Tuple[float, float] = (8.0, 14.0),
                     duration: Optional[float] = None, segments: Optional[int] = None,
                     transition: Tuple[float, float] = (1.0, 2.5), speech_rate: float = 0.8,
                     contradiction_rate: float = 0.1, neutral_rate: float = 0.15,
                     **options) -> SkeletonSequence:
    """Generate a synthetic session: one person doing activities in turn, with speech.

    Args:
        seed: seed of `np.random.default_rng`.
        activities: labels to draw from; default every class of config/activities.yaml.
        fps: camera frame rate.
        segment_duration: (min, max) seconds of one activity.
        duration: stop adding activities once the session is this long (s); default 1 segment per
            activity when `segments` is not given either.
        segments: number of activity segments (overrides `duration`).
        transition: (min, max) seconds between activities (label NO_LABEL, hands move over).
        speech_rate: probability that a segment has a spoken line.
        contradiction_rate: share of lines that name another activity than the one performed.
        neutral_rate: share of lines that name no activity.
        options: as for `generate_clip` (handedness, height, noise, ghosts, drop_rate, occlusions).

    Returns:
        A SkeletonSequence with per-frame labels and utterances; `Utterance.label` is the activity
        the line names (None when it names none).
    """
    rng = np.random.default_rng(seed)
    classes = {a.label: a for a in load_activities()}
    labels = list(activities) if activities else list(classes)
    for label in labels:
        if label not in classes:
            raise ValueError(f'activity {label!r} is not in the activities file')
        if label not in MOTIONS:
            raise ValueError(f'no synthetic motion model for activity {label!r}')
    for name, rate in (('speech_rate', speech_rate), ('contradiction_rate', contradiction_rate),
                       ('neutral_rate', neutral_rate)):
        if not 0.0 <= rate <= 1.0:
            raise ValueError(f'{name} must lie in [0, 1], got {rate}')
    if contradiction_rate + neutral_rate > 1.0:
        raise ValueError('contradiction_rate + neutral_rate must not exceed 1')
    performer = sample_performer(rng, options.pop('handedness', None),
                                 options.pop('height', None), options.pop('noise', None))
    plan = _plan(rng, labels, segment_duration, duration, segments, transition)
    rest = _rest_tracks(np.zeros(1), performer, rng)
    parts, frame_labels, utterances, previous = [], [], [], rest
    for label, length, gap in plan + [(None, 0.0, rng.uniform(*transition))]:
        n_gap, n_seg = int(round(gap * fps)), int(round(length * fps))
        if label:
            seg = _motion(label, np.arange(n_seg) / fps, performer, rng)
            seg.root[:] = (rng.uniform(-0.12, 0.12), 0.0, 0.0)  # stepped along the table
        else:
            seg = rest
        parts.append(_blend(previous, seg, np.arange(n_gap) / max(n_gap, 1)))
        frame_labels += [NO_LABEL] * n_gap
        if label:
            begin = len(frame_labels) / fps
            parts.append(seg)
            frame_labels += [label] * n_seg
            line = _line(rng, classes[label], classes, labels, speech_rate, contradiction_rate,
                         neutral_rate, begin, (len(frame_labels) - 1) / fps)
            utterances += [line] if line else []
            previous = seg
    t = np.arange(len(frame_labels)) / fps
    return _render(_concat(parts), t, performer, rng, np.array(frame_labels),
                   f'synthetic session seed={seed} fps={fps:g}', utterances,
                   ghosts=options.pop('ghosts', None), drop_rate=options.pop('drop_rate', None),
                   occlusions=options.pop('occlusions', True))


def _plan(rng, labels, segment_duration, duration, segments, transition):
    """Return [(label, segment seconds, transition seconds before it)], no label twice in a row."""
    count = segments if segments else (None if duration else len(labels))
    plan, total, last = [], 0.0, None
    while (count is None and total < duration) or (count is not None and len(plan) < count):
        label = rng.choice([x for x in labels if x != last] or labels)
        length, gap = rng.uniform(*segment_duration), rng.uniform(*transition)
        plan.append((str(label), length, gap))
        total += length + gap
        last = label
    return plan


def _line(rng, activity, classes, labels, speech_rate, contradiction_rate, neutral_rate,
          start: float, end: float) -> Optional[Utterance]:
    """Return an utterance timed inside [start, end], or None (no speech in this segment)."""
    if rng.random() >= speech_rate:
        return None
    kind = rng.random()
    if kind < neutral_rate:
        text, named = neutral_line(rng), None
    elif kind < neutral_rate + contradiction_rate and len(labels) > 1:
        named = str(rng.choice([x for x in labels if x != activity.label]))
        text = spoken_line(classes[named], rng)
    else:
        text, named = spoken_line(activity, rng), activity.label
    length = 0.3 + len(text.split()) * rng.uniform(0.25, 0.4)  # speaking time
    first = start + 0.5
    last = max(first, end - 0.3 - length)
    begin = rng.uniform(first, last)
    return Utterance(start=float(begin), end=float(min(begin + length, end)), text=text,
                     label=named, confidence=float(rng.uniform(0.7, 1.0)))


def generate_clips(labels: Sequence[str], clips_per_label: int, seed: int,
                   duration: float = 4.0) -> List[SkeletonSequence]:
    """Generate `clips_per_label` clips of each label, alternately at 30 and 15 fps, seeded."""
    rng = np.random.default_rng(seed)
    return [generate_clip(label, int(rng.integers(2 ** 31)), fps=30.0 if i % 2 == 0 else 15.0,
                          duration=duration)
            for label in labels for i in range(clips_per_label)]
