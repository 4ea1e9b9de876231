"""Enrolment on a real model: skeleton buffer, span checks, calibration, model-file round trip."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from vision_helpers import random_model

from avar_ros.core.activities import UNKNOWN
from avar_ros.core.data.synthetic import generate_clip, generate_clips, UNKNOWN_FIT_TYPES
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.stamps import NS_PER_S
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.skeleton.body25 import JOINT_INDEX
from avar_ros.core.vision.enrollment import (calibrate, enrol_span, EXAMPLE_HOP_FRACTION,
                                             EXAMPLE_SPEEDS, load_with_enrolled, mirrored,
                                             OpenWorldClassifier, same_network, SkeletonBuffer,
                                             span_windows)
from avar_ros.core.vision.enroll_evaluation import cached_trainer, EnrolBudget
from avar_ros.core.vision.openset import CHOSEN_FROM, SCORES

DEFAULT = Path(__file__).resolve().parents[3] / 'models' / 'vision_default.npz'
# Share of its own example windows the enrolled class must win (the pre-issue-9 default model
# embeds waving close to peeling: 4 of 7).
MIN_OWN_EXAMPLES_NAMED = 0.5


@pytest.fixture(scope='module')
def fitted():
    """The default model with an open-set head fitted on a few SYNTHETIC clips."""
    classifier = VisionClassifier.load(DEFAULT)
    return calibrate(classifier, generate_clips(classifier.classes, 4, 31),
                     generate_clips(UNKNOWN_FIT_TYPES, 2, 32), info={'test': True})


@pytest.fixture(scope='module')
def waving():
    """Return refined SYNTHETIC frames of 8 s of a motion the model lacks."""
    return PoseRefiner().refine_sequence(generate_clip('wave', 41, duration=8.0))


def filled(stamps, joints, seconds=30.0):
    buffer = SkeletonBuffer(seconds)
    for t, j in zip(stamps, joints):
        buffer.push(t, j)
    return buffer


def test_buffer_keeps_the_last_seconds_and_cuts_spans(waving):
    stamps, joints = waving
    buffer = filled(stamps, joints, 3.0)
    first = min(t for t in stamps if t >= stamps[-1] - 3 * NS_PER_S)  # int ns
    span_stamps, span_joints = buffer.span(first, stamps[-1])
    assert len(buffer) == len(span_stamps) == np.sum(stamps >= stamps[-1] - 3 * NS_PER_S)
    assert span_joints.shape == (len(span_stamps), 25, 4)
    with pytest.raises(ValueError, match='lies outside the buffer'):
        buffer.span(stamps[0], stamps[-1])
    with pytest.raises(ValueError, match='is before start'):
        buffer.span(stamps[-1], first)
    buffer.reset()
    with pytest.raises(ValueError, match='no skeletons buffered'):
        buffer.span(first, stamps[-1])


def test_span_windows_cut_at_three_speeds_and_refuse_too_few_frames(waving):
    stamps, joints = waving
    windows = span_windows(stamps, joints, 2.0, 8, 0.7)
    seconds = (stamps[-1] - stamps[0]) / NS_PER_S
    per_speed = [(seconds - 2.0 * s) / (EXAMPLE_HOP_FRACTION * 2.0 * s) + 1
                 for s in EXAMPLE_SPEEDS]
    assert len(windows) == pytest.approx(sum(per_speed), abs=3)
    durations = np.array([(w[0][-1] - w[0][0]) / NS_PER_S for w in windows])
    assert np.all(np.abs(durations - 2.0) < 0.1)   # restamped to the window's duration
    assert len({len(w[0]) for w in windows}) >= 3  # but holding more or fewer frames
    assert len(span_windows(stamps[:20], joints[:20], 2.0, 8, 0.7)) == 1  # short: one window
    with pytest.raises(ValueError, match='5 frames in the span, need at least 8'):
        span_windows(stamps[:5], joints[:5], 2.0, 8, 0.7)


def test_mirrored_windows_swap_left_and_right_and_flip_x(waving):
    stamps, joints = waving
    (same, flipped), = mirrored([(stamps, joints)])
    assert same is stamps
    np.testing.assert_array_equal(flipped[:, JOINT_INDEX['LWrist'], 0],
                                  -joints[:, JOINT_INDEX['RWrist'], 0])
    np.testing.assert_array_equal(flipped[:, JOINT_INDEX['LWrist'], 1:],
                                  joints[:, JOINT_INDEX['RWrist'], 1:])
    np.testing.assert_array_equal(mirrored(mirrored([(stamps, joints)]))[0][1], joints)


def test_calibration_rejects_part_of_unknown_and_accepts_the_target_of_known(fitted):
    head = fitted.head
    assert head.fit['tpr'] == 0.985 and head.fit['test'] is True
    assert set(head.fit['auroc']) == set(SCORES)
    assert head.score == max(CHOSEN_FROM, key=head.fit['auroc'].get)
    width = head.prototypes.shape[1] + 300  # the embedding, then posture and motion summary
    assert head.means.shape == (len(fitted.model.classes), width)
    assert head.prototypes.shape[0] == len(fitted.model.classes)


def test_enrolled_class_is_named_saved_and_reloaded(fitted, waving, tmp_path):
    stamps, joints = waving
    buffer = filled(stamps, joints)
    enrolled, count = enrol_span(fitted, buffer, 'wave', 'wave', stamps[0], stamps[-1])
    assert fitted.labels == fitted.model.classes and enrolled.labels[-1] == 'wave'
    assert count == len(span_windows(stamps, joints, fitted.model.window_duration, 8, 0.7))
    windows = span_windows(stamps, joints, fitted.model.window_duration, 8, 0.7)
    p = enrolled.probabilities(windows)
    assert p.shape == (len(windows), len(fitted.model.classes) + 1)
    assert np.mean(p.argmax(1) == len(fitted.model.classes)) >= MIN_OWN_EXAMPLES_NAMED
    path = enrolled.save(tmp_path / 'enrolled.npz')
    again = OpenWorldClassifier.load(path)
    assert again.labels == enrolled.labels and again.verbs() == [('wave', 'wave', ())]
    assert again.head.enrolled[0].provenance[0].startswith('vision_node buffer [')
    assert same_network(again.model, fitted.model)
    np.testing.assert_allclose(again.probabilities(windows), p, atol=1e-4)


@pytest.mark.parametrize('label, reason', [
    ('', 'label is empty'), ('cut', "label 'cut' already exists"),
    ('unknown', "label 'unknown' already exists")])
def test_bad_enrolment_requests_are_refused(fitted, waving, label, reason):
    stamps, joints = waving
    with pytest.raises(ValueError, match=reason):
        enrol_span(fitted, filled(stamps, joints), label, 'v', stamps[0], stamps[-1])


def test_reject_threshold_rules(fitted, waving):
    stamps, joints = waving
    assert fitted.predict(stamps[:60], joints[:60], -1.0).label != UNKNOWN
    assert fitted.predict(stamps[:60], joints[:60], 1.0).label == UNKNOWN
    logits, scores, _ = fitted.outputs([(stamps[:60], joints[:60])])
    fitted_rule = fitted.predict(stamps[:60], joints[:60], 0.0).label == UNKNOWN
    assert fitted_rule == bool(scores[0] < fitted.head.threshold)


def test_a_model_without_head_never_answers_unknown_and_cannot_enrol(waving):
    stamps, joints = waving
    plain = OpenWorldClassifier.load(DEFAULT)
    if plain.head is not None:
        pytest.skip('the default model ships with an open-set head')
    assert plain.predict(stamps[:60], joints[:60]).label != UNKNOWN
    with pytest.raises(ValueError, match='no open-set head'):
        plain.enrolled('wave', 'wave', [(stamps[:60], joints[:60])], [])


def test_an_enrolled_file_of_another_network_is_passed_over(fitted, waving, tmp_path):
    stamps, joints = waving
    enrolled, _ = enrol_span(fitted, filled(stamps, joints), 'wave', 'wave', stamps[0],
                             stamps[-1])
    path = enrolled.save(tmp_path / 'enrolled.npz')
    loaded, note = load_with_enrolled(DEFAULT, path)
    assert loaded.labels[-1] == 'wave' and note.startswith('enrolled classes from')
    base = fitted.classifier.model
    other = replace(base, weights={k: v + 1.0 for k, v in base.weights.items()})
    changed = OpenWorldClassifier.with_head(VisionClassifier(other), fitted.head)
    changed_path = changed.save(tmp_path / 'changed.npz')
    loaded, note = load_with_enrolled(changed_path, path)
    assert 'wave' not in loaded.labels and 'its network is not that of' in note
    assert load_with_enrolled(DEFAULT, tmp_path / 'none.npz')[1] == ''


def test_cached_trainer_trains_once_per_classes_and_budget(tmp_path):
    calls = []

    def trainer(sequences, classes, budget):
        calls.append(list(classes))
        return VisionClassifier(random_model('conf1', seed=len(calls)))

    cached = cached_trainer(tmp_path, trainer)
    first = cached([], ['a', 'b'], EnrolBudget())
    again = cached([], ['a', 'b'], EnrolBudget(test_clips=3))  # not a training field
    assert calls == [['a', 'b']] and same_network(first.model, again.model)
    cached([], ['a', 'b'], EnrolBudget(epochs=2))
    cached([], ['a', 'c'], EnrolBudget())
    assert len(calls) == 3 and len(list(tmp_path.glob('*.npz'))) == 3
