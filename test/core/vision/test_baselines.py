"""LR / RF baselines: summary features, fit / predict shapes, the seeds arithmetic."""
import numpy as np
import pytest
from vision_helpers import training_windows

from avar_ros.core.vision.baselines import (baseline_probabilities, BASELINES, fit_baselines,
                                            make_baseline, summary_features)
from avar_ros.core.vision.features import node_features
from avar_ros.core.vision.seeds import (accuracy_record, clip_votes, split_parts, t_interval,
                                        wilson_interval)

CLASSES = ['sweep', 'cut', 'roll']


@pytest.fixture(scope='module')
def windows():
    """SYNTHETIC clips of three activities, 5 per class, windowed as for training."""
    return training_windows(CLASSES, 5, 3.0, 20)


def test_summary_features_are_mean_std_range_per_joint_and_feature(windows):
    x = summary_features(windows.stamps, windows.joints, windows.is_3d)
    assert x.shape == (len(windows.labels), 3 * 25 * 9) and np.all(np.isfinite(x))
    grid = node_features(windows.stamps[:1], windows.joints[:1], True).reshape(10, 25, 9)
    wrist = grid[:, 7, 4]  # joint 7 (LWrist), feature 4
    np.testing.assert_allclose(x[0, 7 * 9 + 4], wrist.mean(), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(x[0, 225 + 7 * 9 + 4], wrist.std(), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(x[0, 450 + 7 * 9 + 4], np.ptp(wrist), rtol=1e-5, atol=1e-6)


def test_baselines_fit_and_give_probabilities_for_every_class(windows):
    parts = split_parts(windows, seed=0)
    train = parts['train']
    x = summary_features(train.stamps, train.joints, True)
    fitted = fit_baselines(x, train.labels, seed=0)
    assert set(fitted) == set(BASELINES)
    test = parts['test']
    x_test = summary_features(test.stamps, test.joints, True)
    for model in fitted.values():
        p = baseline_probabilities(model, x_test, len(CLASSES) + 1)  # a class never trained on
        assert p.shape == (len(test.labels), 4)
        np.testing.assert_allclose(p.sum(1), 1.0)
        assert np.all(p[:, 3] == 0)
        assert np.mean(p.argmax(1) == test.labels) > 0.5  # chance: 1/3


def test_unknown_baseline_is_named():
    with pytest.raises(ValueError, match="unknown baseline 'svm'"):
        make_baseline('svm', 0)


def test_split_parts_keep_speed_variants_in_training_only(windows):
    parts = split_parts(windows, seed=1)
    assert set(np.unique(parts['train'].speeds)) == {1 / 1.2, 1.0, 1.2}
    assert set(np.unique(parts['test'].speeds)) == {1.0}
    assert not set(parts['train'].clips) & set(parts['test'].clips)


def test_wilson_interval_matches_the_textbook_value():
    low, high = wilson_interval(8, 10)
    assert low == pytest.approx(0.4902, abs=1e-4) and high == pytest.approx(0.9433, abs=1e-4)
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)


def test_t_interval_over_three_seeds():
    mean, half = t_interval([0.90, 0.92, 0.94])
    assert mean == pytest.approx(0.92)
    assert half == pytest.approx(4.302653 * 0.02 / np.sqrt(3), rel=1e-5)
    assert np.isnan(t_interval([0.9])[1])


def test_clip_vote_is_the_majority_ties_by_summed_probability():
    p = np.array([[0.9, 0.1], [0.6, 0.4], [0.2, 0.8],   # clip 0: two votes for class 0
                  [0.45, 0.55], [0.9, 0.1]])             # clip 1: a tie, class 0 sums higher
    ids, voted = clip_votes(p, np.array([0, 0, 0, 1, 1]))
    assert list(ids) == [0, 1] and list(voted) == [0, 0]
    record = accuracy_record(p, np.array([0, 0, 0, 1, 1]), np.array([0, 0, 0, 1, 1]))
    assert record['window']['correct'] == 3 and record['clip']['correct'] == 1
