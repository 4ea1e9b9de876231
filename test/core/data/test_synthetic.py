"""Tests of the synthetic kitchen-activity generator."""
import numpy as np
import pytest
from sklearn.ensemble import RandomForestClassifier

from avar_ros.cli.data import clip_features
from avar_ros.core.activities import load_activities
from avar_ros.core.data.sequence import NO_LABEL
from avar_ros.core.data.synthetic import (BEHIND_TABLE, FOREARM, MOTIONS, UPPER_ARM,
                                          generate_clip, generate_session)
from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX as J

LABELS = [a.label for a in load_activities()]


def _person(frame):
    """Return the detection with most joints (the generator's person; ghosts have few)."""
    return max(frame, key=lambda s: (s[:, 3] > 0).sum())


def _track(sequence, joint):
    """Return positions (F, 3) of one joint of the person, NaN where undetected."""
    out = np.full((len(sequence), 3), np.nan)
    for i, frame in enumerate(sequence.frames):
        if len(frame):
            s = _person(frame)
            if s[joint, 3] > 0:
                out[i] = s[joint, :3]
    return out


def test_every_configured_activity_has_a_motion_model():
    assert set(LABELS) <= set(MOTIONS)


@pytest.mark.parametrize('label', LABELS)
def test_clip_is_deterministic_per_seed(label):
    a, b, c = generate_clip(label, 7), generate_clip(label, 7), generate_clip(label, 8)
    assert np.array_equal(a.stamps, b.stamps)
    assert all(np.array_equal(x, y) for x, y in zip(a.frames, b.frames))
    assert len(a) != len(c) or not np.array_equal(a.padded()[0], c.padded()[0])


@pytest.mark.parametrize('fps', [30.0, 15.0])
def test_clip_has_label_stamps_and_drops_at_the_given_rate(fps):
    clip = generate_clip('cut', 3, fps=fps, duration=4.0, drop_rate=0.1)
    assert clip.is_3d and set(clip.labels) == {'cut'}
    steps = np.diff(clip.stamps)
    assert np.all(steps > 0)
    assert np.median(steps) == pytest.approx(1 / fps, abs=3e-3)
    assert steps.max() > 1.5 / fps  # dropped frames leave gaps
    assert 0.7 * 4 * fps < len(clip) < 4 * fps


def test_legs_behind_the_table_are_never_detected():
    clip = generate_clip('roll', 4)
    for joint in (J[n] for n in BEHIND_TABLE):
        assert np.isnan(_track(clip, joint)).all()


def test_ghosts_appear_with_very_unsure_joints():
    clip = generate_clip('stir', 5, ghosts=2)
    ghosts = [s for f in clip.frames for s in f if (s[:, 3] > 0).sum() < 10]
    assert ghosts
    assert all(s[s[:, 3] > 0, 3].min() < 0.2 for s in ghosts)
    assert max(len(f) for f in clip.frames) >= 2


def test_hands_are_occluded_for_moments():
    clip = generate_clip('wipe', 6, duration=20.0, ghosts=0)
    wrists = np.stack([np.isnan(_track(clip, J[n])[:, 0]) for n in ('RWrist', 'LWrist')])
    runs = max(np.diff(np.flatnonzero(np.diff(np.r_[0, w, 0]))).max() for w in wrists.astype(int))
    assert runs >= 4  # several consecutive frames, not only single misses


def test_arm_bones_keep_their_length():
    clip = generate_clip('sweep', 9, height=1.8, noise=0.0, ghosts=0)
    expected = {(J['RShoulder'], J['RElbow']): UPPER_ARM * 1.8,
                (J['RElbow'], J['RWrist']): FOREARM * 1.8}
    for bone in BODY_25.bones:
        if bone in expected:
            a, b = (_track(clip, j) for j in bone)
            length = np.linalg.norm(a - b, axis=1)
            assert np.nanmedian(length) == pytest.approx(expected[bone], abs=0.01)


def test_left_handed_person_works_with_the_left_hand():
    def speed(clip, joint):
        return np.nanmedian(np.linalg.norm(np.diff(_track(clip, J[joint]), axis=0), axis=1))

    right = generate_clip('cut', 10, handedness='right', ghosts=0, noise=0.0)
    left = generate_clip('cut', 10, handedness='left', ghosts=0, noise=0.0)
    assert speed(right, 'RWrist') > 2 * speed(right, 'LWrist')
    assert speed(left, 'LWrist') > 2 * speed(left, 'RWrist')


def test_unknown_label_and_option_are_refused():
    with pytest.raises(ValueError, match='juggle'):
        generate_clip('juggle', 0)
    with pytest.raises(ValueError, match='colour'):
        generate_clip('cut', 0, colour='red')


def test_activities_are_learnable_from_motion_not_from_position():
    def dataset(seeds, absolute):
        x = [clip_features(generate_clip(label, s * 10 + k), absolute)
             for s in seeds for k, label in enumerate(LABELS)]
        return np.nan_to_num(np.array(x)), np.tile(np.arange(len(LABELS)), len(seeds))

    scores = {}
    for absolute in (False, True):
        x_train, y_train = dataset(range(40), absolute)
        x_test, y_test = dataset(range(100, 115), absolute)
        model = RandomForestClassifier(100, random_state=0).fit(x_train, y_train)
        scores[absolute] = (model.predict(x_test) == y_test).mean()
    assert scores[False] > 0.75
    assert scores[True] < scores[False] - 0.15


def test_session_has_transitions_segments_and_timed_speech():
    session = generate_session(11, segments=4, speech_rate=1.0, contradiction_rate=0.0,
                               neutral_rate=0.0)
    labels = session.labels
    assert labels[0] == NO_LABEL and labels[-1] == NO_LABEL
    segments = [(labels[i], session.stamps[i]) for i in range(len(labels))
                if labels[i] != NO_LABEL and (i == 0 or labels[i - 1] != labels[i])]
    assert len(segments) == 4
    assert all(a[0] != b[0] for a, b in zip(segments, segments[1:]))
    assert len(session.utterances) == 4
    for u in session.utterances:
        inside = labels[(session.stamps >= u.start) & (session.stamps <= u.end)]
        assert set(inside) == {u.label}
        assert u.end > u.start


def test_session_speech_rates_control_neutral_and_contradicting_lines():
    neutral = generate_session(12, segments=5, speech_rate=1.0, neutral_rate=1.0,
                               contradiction_rate=0.0)
    assert [u.label for u in neutral.utterances] == [None] * 5
    contra = generate_session(12, segments=5, speech_rate=1.0, neutral_rate=0.0,
                              contradiction_rate=1.0)
    for u in contra.utterances:
        performed = set(contra.labels[(contra.stamps >= u.start) & (contra.stamps <= u.end)])
        assert u.label is not None and u.label not in performed
    silent = generate_session(12, segments=3, speech_rate=0.0)
    assert silent.utterances == []


def test_session_duration_and_activity_subset():
    session = generate_session(13, activities=['wipe', 'mix'], duration=40.0, fps=15.0)
    assert session.duration >= 35.0
    assert set(session.labels) == {NO_LABEL, 'wipe', 'mix'}
    with pytest.raises(ValueError, match='juggle'):
        generate_session(0, activities=['juggle'])
