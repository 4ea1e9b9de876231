"""The generator's non-kitchen motions (SYNTHETIC): each shows its cue; fit and test split."""
import numpy as np
import pytest

from avar_ros.core.activities import load_activities
from avar_ros.core.data.synthetic import (generate_clip, generate_clips, MOTIONS, OTHER_MOTIONS,
                                          UNKNOWN_FIT_TYPES, UNKNOWN_TEST_TYPES)
from avar_ros.core.skeleton.body25 import JOINT_INDEX as J


def track(clip, joint):
    """Return (F, 3) camera-frame positions of one joint of the person, NaN where undetected."""
    out = np.full((len(clip), 3), np.nan)
    for i, frame in enumerate(clip.frames):
        if len(frame):
            person = max(frame, key=lambda s: (s[:, 3] > 0).sum())
            if person[joint, 3] > 0:
                out[i] = person[joint, :3]
    return out


def test_fit_and_test_types_are_disjoint_and_cover_every_other_motion():
    assert not set(UNKNOWN_FIT_TYPES) & set(UNKNOWN_TEST_TYPES)
    assert set(UNKNOWN_FIT_TYPES) | set(UNKNOWN_TEST_TYPES) == set(OTHER_MOTIONS)
    assert not set(OTHER_MOTIONS) & ({a.label for a in load_activities()} | set(MOTIONS))


@pytest.mark.parametrize('label', sorted(OTHER_MOTIONS))
def test_other_motion_is_deterministic_and_labelled(label):
    a, b = generate_clip(label, 3), generate_clip(label, 3)
    assert set(a.labels) == {label} and a.is_3d
    assert np.array_equal(a.stamps, b.stamps)
    assert all(np.array_equal(x, y) for x, y in zip(a.frames, b.frames))
    assert all(np.all(np.isfinite(f)) for f in a.frames)


def test_walking_past_moves_the_body_across_the_view():
    neck = track(generate_clip('walk_past', 5, ghosts=0), J['Neck'])
    assert np.nanmax(neck[:, 0]) - np.nanmin(neck[:, 0]) > 1.2  # metres, camera x


@pytest.mark.parametrize('label', ['reach_shelf', 'stretch', 'wave'])
def test_raised_hands_go_above_the_shoulders(label):
    clip = generate_clip(label, 6, ghosts=0, handedness='right')
    wrist, shoulder = track(clip, J['RWrist']), track(clip, J['RShoulder'])
    assert np.nanmin(wrist[:, 1] - shoulder[:, 1]) < -0.1  # camera y points down


def test_crouching_lowers_the_neck():
    neck = track(generate_clip('crouch', 7, ghosts=0, duration=6.0), J['Neck'])
    assert np.nanmax(neck[:, 1]) - np.nanmin(neck[:, 1]) > 0.25


def test_drinking_brings_the_hand_to_the_mouth():
    clip = generate_clip('drink', 8, ghosts=0, handedness='right', duration=6.0)
    distance = np.linalg.norm(track(clip, J['RWrist']) - track(clip, J['Nose']), axis=1)
    assert np.nanmin(distance) < 0.12


def test_generate_clips_alternates_frame_rates_and_is_seeded():
    clips = generate_clips(['idle', 'cut'], 2, 9)
    assert [c.labels[0] for c in clips] == ['idle', 'idle', 'cut', 'cut']
    rates = [1 / np.median(np.diff(c.stamps)) for c in clips]
    np.testing.assert_allclose(rates, [30, 15, 30, 15], rtol=0.05)
    assert np.array_equal(generate_clips(['idle'], 1, 9)[0].stamps, clips[0].stamps)
