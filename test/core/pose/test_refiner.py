"""Unit and property tests of the pose refiner core: validation, selection, smoothing."""
import numpy as np
import pytest

from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.pose.selection import select_robust, select_thesis
from avar_ros.core.pose.smoothing import SkeletonSmoother
from avar_ros.core.pose.validation import sanitise_detections
from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX

FEET = [JOINT_INDEX[n] for n in ('LBigToe', 'LSmallToe', 'LHeel', 'RBigToe', 'RSmallToe',
                                 'RHeel', 'LAnkle', 'RAnkle')]


def person(rng, centre=(0.0, 0.0, 2.0), confidence=0.8, feet_missing=True):
    """A solid person: every joint near `centre`, sure of its joints, feet undetected."""
    s = np.zeros((25, 4), np.float32)
    s[:, :3] = np.asarray(centre) + rng.normal(0, 0.2, (25, 3))
    s[:, 3] = confidence + rng.uniform(0, 0.15, 25)
    if feet_missing:
        s[FEET] = 0.0
    return s


def ghost(rng, unsure_joint=5, unsure=0.02):
    """A ghost skeleton on an object: mostly sure joints but one very unsure."""
    s = person(rng, centre=(1.0, 0.5, 2.5), confidence=0.9, feet_missing=False)
    s[unsure_joint, 3] = unsure
    return s


def test_smoothing_keeps_constant_stream():
    rng = np.random.default_rng(1)
    s = person(rng, feet_missing=False)
    smoother = SkeletonSmoother(5 / 30)
    for i in range(12):
        out = smoother.push(i / 30, s)
        np.testing.assert_allclose(out, s, rtol=1e-6)


def test_smoothing_matches_algorithm_3_by_hand():
    smoother = SkeletonSmoother(0.2)
    frames = np.zeros((3, 25, 4), np.float32)
    frames[:, 0] = [[1, 2, 3, 0.9], [3, 4, 5, 0.6], [0, 0, 0, 0.0]]  # joint 0 missing in frame 3
    frames[:, 1] = [[1, 1, 1, 0.5], [2, 2, 2, 0.5], [3, 3, 3, 0.5]]
    smoother.push(0.0, frames[2] + 7)  # older than 0.2 s at the end: left out
    for i, f in enumerate(frames):
        out = smoother.push(0.1 * (i + 1) + 0.1, f)
    np.testing.assert_allclose(out[0], [2, 3, 4, 0.5], rtol=1e-6)
    np.testing.assert_allclose(out[1], [2, 2, 2, 0.5], rtol=1e-6)
    np.testing.assert_allclose(out[2], [0, 0, 0, 0], atol=0)  # missing in all frames


def test_smoothing_covers_the_same_seconds_at_15_and_30_fps():
    for fps, frames in ((30, 5), (15, 3), (5, 1)):
        smoother = SkeletonSmoother(0.15)
        for i in range(10):
            skeleton = np.zeros((25, 4), np.float32)
            skeleton[:, 0], skeleton[:, 3] = i, 1.0
            out = smoother.push(i / fps, skeleton)
        assert out[0, 0] == pytest.approx(np.mean(np.arange(10 - frames, 10))), fps


def test_smoothing_duration_must_not_be_negative():
    with pytest.raises(ValueError, match='>= 0 s'):
        SkeletonSmoother(-0.1)


def test_thesis_rule_picks_highest_minimum_and_breaks_ties_deterministically():
    rng = np.random.default_rng(2)
    a = person(rng, feet_missing=False, confidence=0.5)
    b = person(rng, feet_missing=False, confidence=0.7)
    assert select_thesis(np.stack([a, b])) == 1
    tied = np.stack([a, a, a])
    assert select_thesis(tied) == 0


def test_thesis_rule_degenerates_when_feet_are_undetected():
    rng = np.random.default_rng(3)
    real = person(rng)  # min confidence 0 (feet behind the table)
    spurious = ghost(rng, unsure=0.05)  # min 0.05 > 0
    assert select_thesis(np.stack([real, spurious])) == 1


@pytest.mark.parametrize('seed', range(25))
def test_ghost_never_beats_solid_person(seed):
    rng = np.random.default_rng(seed)
    real = person(rng)
    ghosts = [ghost(rng, unsure_joint=int(rng.integers(25)), unsure=float(rng.uniform(0.01, 0.1)))
              for _ in range(int(rng.integers(1, 4)))]
    order = rng.permutation(len(ghosts) + 1)
    frame = np.stack([([real] + ghosts)[i] for i in order])
    index, _ = select_robust(frame, np.full(len(frame), -1), 8, None, -1, 1.0, 0.5)
    assert order[index] == 0


def test_robust_rule_follows_the_tracked_person():
    rng = np.random.default_rng(4)
    tracked = person(rng, centre=(0, 0, 2), confidence=0.6)
    other = person(rng, centre=(1.5, 0, 2), confidence=0.8)  # a bit surer, far away
    frame = np.stack([other, tracked])
    index, continues = select_robust(frame, np.array([-1, -1]), 8, tracked, -1, 1.0, 0.5)
    assert (index, continues) == (1, True)
    index, continues = select_robust(frame, np.array([-1, -1]), 8, None, -1, 1.0, 0.5)
    assert (index, continues) == (0, False)


def test_sanitise_keeps_good_joints_and_drops_malformed_skeletons():
    rng = np.random.default_rng(5)
    good = person(rng, feet_missing=False)
    bad = good.copy()
    bad[3, 0] = np.nan
    bad[4, 3] = -0.5
    bad[6, 3] = 1.5
    out, ids, issues = sanitise_detections([good, bad, good[:18]], [7, 8, 9])
    assert out.shape == (2, 25, 4) and list(ids) == [7, 8]
    assert issues == {'non_finite_joint': 1, 'negative_confidence': 1,
                      'confidence_above_one': 1, 'wrong_joint_count': 1}
    np.testing.assert_array_equal(out[1, 3], 0)
    np.testing.assert_array_equal(out[1, 4], 0)
    assert out[1, 6, 3] == 1.0
    np.testing.assert_array_equal(out[1, 7:], good[7:])


def test_refiner_rejects_bad_frames_without_losing_good_ones():
    rng = np.random.default_rng(6)
    real = person(rng)
    refiner = PoseRefiner(smoothing_duration=0.0)
    assert refiner.process(1.0, [real, ghost(rng)]) is not None
    assert refiner.process(0.5, [real]) is None
    assert refiner.last_rejection == 'stamp_not_increasing'
    assert refiner.process(1.1, [real], model='COCO') is None
    assert refiner.last_rejection == 'unknown_model'
    assert refiner.process(1.2, [real] * 500) is None
    assert refiner.last_rejection == 'too_many_skeletons'
    assert refiner.process(1.3, []) is None
    assert refiner.last_rejection == 'no_skeleton'
    out = refiner.process(1.4, [real])
    detected = real[:, 3] > 0
    np.testing.assert_allclose(out[detected], real[detected])
    assert refiner.counters['frames_in'] == 6 and refiner.counters['frames_out'] == 2


def test_refiner_works_on_2d_pixels():
    rng = np.random.default_rng(7)
    real = person(rng, centre=(640, 360, 0), confidence=0.7)
    real[:, 2] = 0
    real[:, :2] = np.asarray([640, 360]) + rng.normal(0, 60, (25, 2))
    out = PoseRefiner().process(0.0, [ghost(rng), real])
    detected = real[:, 3] > 0
    np.testing.assert_allclose(out[detected], real[detected])


def test_robust_selection_wins_on_frames_with_ghosts():
    """On a stream with ghosts and undetected feet, count how often each rule finds the person."""
    rng = np.random.default_rng(8)
    hits = {'thesis': 0, 'robust': 0}
    for selection in hits:
        refiner = PoseRefiner(selection=selection, smoothing_duration=0.0)
        for t in range(100):
            real = person(rng, centre=(0.01 * t, 0, 2))
            frame = [ghost(rng, unsure=float(rng.uniform(0.02, 0.2))), real]
            out = refiner.process(t / 30, frame)
            detected = real[:, 3] > 0
            hits[selection] += bool(np.allclose(out[detected], real[detected]))
    assert hits['robust'] == 100
    assert hits['thesis'] < 10


def test_layout_table_has_24_bones_over_25_joints():
    assert BODY_25.num_joints == 25 and len(BODY_25.bones) == 24
    assert {j for bone in BODY_25.bones for j in bone} == set(range(25))


def test_weak_ghost_does_not_take_over_when_the_person_is_missed_for_a_frame():
    rng = np.random.default_rng(9)
    refiner = PoseRefiner(smoothing_duration=0.0)
    weak = ghost(rng, unsure_joint=12)
    weak[:10] = 0.0  # a ghost of 15 joints, one of them very unsure
    real = person(rng)
    assert refiner.process(0.0, [real, weak]) is not None
    assert refiner.process(1 / 30, [weak]) is None
    assert refiner.last_rejection == 'followed_person_lost'
    assert refiner.process(2 / 30, [weak, real]) is not None
    assert refiner.counters['person_switches'] == 0
    # gone for longer than max_gap: whoever is there is followed
    assert refiner.process(2.0, [weak]) is not None


def test_hidden_hand_does_not_count_as_a_change_of_person():
    rng = np.random.default_rng(10)
    refiner = PoseRefiner()
    base = person(rng)
    for i in range(30):
        frame = base.copy()
        frame[:, 0] += 0.005 * i
        if i % 3 == 0:
            frame[[JOINT_INDEX['RWrist'], JOINT_INDEX['RElbow']]] = 0.0
        refiner.process(i / 30, [frame])
    assert refiner.counters['person_switches'] == 0
    assert refiner.counters['frames_out'] == 30
