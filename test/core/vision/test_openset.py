"""Open-set head: scores, threshold fitting, enrolment of prototypes, JSON round trip."""
from dataclasses import replace

import numpy as np
import pytest

from avar_ros.core.vision.openset import (ABSORBED, auroc, class_prototypes, enrol,
                                          fit_open_set, fit_temperature, fpr_at_tpr,
                                          MAHALANOBIS_GAIN, open_set_metrics, OpenSetHead,
                                          SCORES, shared_whitening, SHRINKAGE, window_summary)

CLASSES = ['a', 'b', 'c']


def clusters(rng, n=60, dimension=16, spread=0.15):
    """Return embeddings, logits and labels of three tight clusters on orthogonal axes."""
    labels = np.repeat(np.arange(3), n)
    centres = np.eye(dimension)[:3] * 3.0
    embeddings = centres[labels] + spread * rng.normal(size=(len(labels), dimension))
    logits = embeddings[:, :3] + rng.normal(size=(len(labels), 3))
    return embeddings, logits, labels


def postures(rng, labels, spread=0.1):
    """Return (N, 6) window summaries: per class a posture, with noise."""
    return np.eye(6)[labels] + spread * rng.normal(size=(len(labels), 6))


def mahalanobis_head(seed):
    """Return (rng, embeddings, logits, labels, summaries, head) of a `mahalanobis` head."""
    rng = np.random.default_rng(seed)
    e, z, y = clusters(rng)
    summaries = postures(rng, y)
    head = fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0, score='mahalanobis',
                        summaries=summaries)
    return rng, e, z, y, summaries, head


def test_window_summary_is_the_posture_then_the_mean_speed_and_acceleration():
    features = np.zeros((1, 2 * 25, 9))
    features[0, :25, :3] = 1.0     # frame 0: every joint at (1, 1, 1)
    features[0, 25:, :3] = 3.0     # frame 1: at (3, 3, 3)
    features[0, :25, 3:6] = [3.0, 4.0, 0.0]   # RMS velocity per axis
    features[0, 25:, 3:6] = [1.0, 0.0, 2.0]
    features[0, :, 6:] = [2.0, 5.0, 1.0]       # RMS acceleration per axis
    posture = window_summary(features, 'posture')
    assert posture.shape == (1, 150)
    np.testing.assert_allclose(posture[0, :75], 2.0)
    np.testing.assert_allclose(posture[0, 75:], 1.0)
    summary = window_summary(features)
    assert summary.shape == (1, 300)
    np.testing.assert_allclose(summary[0, :150], posture[0])
    motion = summary[0, 150:].reshape(25, 6)   # per joint: velocity, acceleration means
    np.testing.assert_allclose(motion, np.tile([2.0, 2.0, 1.0, 2.0, 5.0, 1.0], (25, 1)))
    with pytest.raises(ValueError, match='summary must be one of'):
        window_summary(features, 'motion')


def test_shared_whitening_gives_the_mahalanobis_distance_of_the_shrunk_covariance():
    rng = np.random.default_rng(5)
    labels = np.repeat(np.arange(2), 200)
    x = rng.normal(size=(400, 3)) @ np.array([[2.0, 0, 0], [1.0, 0.5, 0], [0, 0, 0.1]])
    x[labels == 1] += 5.0
    means, whiten = shared_whitening(x, labels, 2)
    np.testing.assert_allclose(means, [x[labels == 0].mean(0), x[labels == 1].mean(0)])
    residual = x - means[labels]
    cov = residual.T @ residual / 400
    cov += SHRINKAGE * np.trace(cov) / 3 * np.eye(3)
    probe = rng.normal(size=(5, 3))
    d = probe - means[0]
    np.testing.assert_allclose(((d @ whiten) ** 2).sum(1),
                               np.einsum('bi,ij,bj->b', d, np.linalg.inv(cov), d))


def test_auroc_counts_pairs_and_ties():
    assert auroc([2.0, 3.0], [0.0, 1.0]) == 1.0
    assert auroc([0.0], [1.0]) == 0.0
    assert auroc([1.0, 1.0], [1.0]) == 0.5
    assert auroc([1.0, 3.0], [2.0]) == 0.5


def test_fpr_at_tpr_is_the_share_of_unknown_above_the_known_quantile():
    known = np.arange(100.0)
    assert fpr_at_tpr(known, [2.0, 50.0, 99.0, -1.0], 0.95) == 0.5


def test_temperature_scaling_recovers_a_known_temperature():
    rng = np.random.default_rng(0)
    true_logits = rng.normal(size=(4000, 5)) * 2.0
    p = np.exp(true_logits) / np.exp(true_logits).sum(1, keepdims=True)
    labels = np.array([rng.choice(5, p=row) for row in p])
    assert fit_temperature(true_logits * 3.0, labels) == pytest.approx(3.0, rel=0.1)


def test_prototypes_are_unit_means_and_radii_medians():
    e = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 0.0]])
    protos, radii = class_prototypes(e, np.array([0, 0, 1, 1]), 2)
    np.testing.assert_allclose(protos, [[2 ** -0.5, 2 ** -0.5], [1.0, 0.0]])
    np.testing.assert_allclose(radii, [1 - 2 ** -0.5, 1e-3])
    with pytest.raises(ValueError, match=r'no window of class index \[2\]'):
        class_prototypes(e, np.array([0, 0, 1, 1]), 3)


@pytest.mark.parametrize('score', SCORES)
def test_fitted_threshold_accepts_the_target_share_of_known_windows(score):
    rng = np.random.default_rng(1)
    e, z, y = clusters(rng)
    mask = np.arange(len(y)) % 2 == 0
    summaries = postures(rng, y)
    head = fit_open_set(z, e, y, CLASSES, mask, tpr=0.9, score=score, summaries=summaries)
    accepted = head.accepted(z[~mask], e[~mask], summaries[~mask])
    assert head.score == score
    assert accepted.mean() == pytest.approx(0.9, abs=1 / 90 + 1e-9)


def test_the_score_that_separates_unknown_best_is_chosen_and_rejects_it():
    rng = np.random.default_rng(2)
    e, z, y = clusters(rng)
    # unknown: an unseen direction, yet confident logits (max softmax is fooled, distance is not)
    u = np.eye(16)[5] * 3.0 + 0.15 * rng.normal(size=(50, 16))
    u[:, 0] += 3.0
    u_logits = np.tile([8.0, 0.0, 0.0], (50, 1))
    head = fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0, u_logits, u)
    assert head.fit['auroc']['prototype'] > 0.99 > head.fit['auroc']['msp']
    assert head.score in ('prototype', 'combined')
    assert not head.accepted(u_logits, u).any()


def test_mahalanobis_sees_a_posture_the_embedding_misses():
    rng = np.random.default_rng(6)
    e, z, y = clusters(rng)
    summaries = postures(rng, y)
    # unknown: embedded like class a with confident logits, but in a posture of no class
    u = np.eye(16)[0] * 3.0 + 0.15 * rng.normal(size=(50, 16))
    u_summaries = np.eye(6)[5] + 0.1 * rng.normal(size=(50, 6))
    u_logits = np.tile([8.0, 0.0, 0.0], (50, 1))
    head = fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0, u_logits, u,
                        summaries=summaries, unknown_summaries=u_summaries)
    assert head.fit['auroc']['mahalanobis'] > 0.99
    assert head.fit['auroc']['prototype'] < 0.7 and head.score == 'mahalanobis'
    assert not head.accepted(u_logits, u, u_summaries).any()
    with pytest.raises(ValueError, match='needs window summaries'):
        head.scores(u_logits, u)
    with pytest.raises(ValueError, match='cannot be fitted'):
        fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0, score='mahalanobis')


def test_an_enrolled_class_gets_its_mean_and_is_accepted_by_mahalanobis():
    rng, e, z, y, summaries, head = mahalanobis_head(7)
    new = np.eye(16)[7] * 3.0 + 0.15 * rng.normal(size=(20, 16))
    new_summaries = np.eye(6)[4] + 0.1 * rng.normal(size=(20, 6))
    new_logits = rng.normal(size=(20, 3))
    assert not head.accepted(new_logits, new, new_summaries).any()
    with pytest.raises(ValueError, match='need their summaries'):
        enrol(head, 'd', 'dance', new[:5], ['test'])
    added = enrol(head, 'd', 'dance', new[:5], ['test'], summaries=new_summaries[:5])
    np.testing.assert_allclose(added.enrolled[0].mean,
                               np.concatenate([new[:5], new_summaries[:5]], 1).mean(0))
    with pytest.raises(ValueError, match='needs the window summaries'):
        added.logits(new_logits, new)
    logits = added.logits(new_logits, new, new_summaries)
    assert (logits[5:].argmax(1) == 3).all()
    assert added.accepted(logits[5:], new[5:], new_summaries[5:]).mean() >= 0.9
    old = added.logits(z, e, summaries)
    np.testing.assert_allclose(old[:, :3], z)
    assert (old.argmax(1) == z.argmax(1)).mean() >= 0.97  # ABSORBED: 3 % may switch
    back = OpenSetHead.from_json(added.to_json(), CLASSES, 16)
    np.testing.assert_allclose(back.scores(logits, new, new_summaries),
                               added.scores(logits, new, new_summaries), atol=1e-3)
    broken = added.to_json()
    broken['means'] = broken['means'][:2]
    with pytest.raises(ValueError, match='means'):
        OpenSetHead.from_json(broken, CLASSES, 16)


def test_a_mirrored_mean_is_a_second_mode_of_the_enrolled_class():
    rng, e, z, y, summaries, head = mahalanobis_head(8)
    right = np.eye(16)[7] * 3.0 + 0.15 * rng.normal(size=(20, 16))
    left = np.eye(16)[8] * 3.0 + 0.15 * rng.normal(size=(20, 16))
    posture = np.eye(6)[4] + 0.1 * rng.normal(size=(40, 6))
    single = enrol(head, 'd', 'dance', right[:5], ['test'], summaries=posture[:5])
    added = enrol(head, 'd', 'dance', right[:5], ['test'], summaries=posture[:5],
                  mirrored=(left[:5], posture[20:25]))
    np.testing.assert_allclose(added.enrolled[0].mirror_mean,
                               np.concatenate([left[:5], posture[20:25]], 1).mean(0))
    both = np.concatenate([right[5:], left[5:]])
    both_summaries = np.concatenate([posture[5:20], posture[25:]])
    logits = rng.normal(size=(30, 3))
    d = added.mahalanobis(both, both_summaries)[:, 3]
    to_right = single.mahalanobis(both, both_summaries)[:, 3]
    np.testing.assert_allclose(d[:15], to_right[:15])   # the nearer mean counts
    assert (d[15:] < to_right[15:]).all()
    assert (added.logits(logits, both, both_summaries).argmax(1) == 3).all()
    back = OpenSetHead.from_json(added.to_json(), CLASSES, 16)
    np.testing.assert_allclose(back.enrolled[0].mirror_mean, added.enrolled[0].mirror_mean,
                               atol=1e-6)


def test_the_offset_lets_absorbed_of_the_rightly_named_remembered_windows_switch():
    rng, e, z, y, summaries, head = mahalanobis_head(9)
    held = np.arange(len(y)) % 2 == 1
    assert len(head.memory_correct) == len(head.memory) == len(head.memory_logits) == 90
    np.testing.assert_allclose(head.memory_logits, z[held])  # 30 per class: all held ones
    np.testing.assert_array_equal(head.memory_correct, z[held].argmax(1) == y[held])
    new, new_summaries = e[:5] + 0.05, summaries[:5]   # right beside class a
    added = enrol(head, 'd', 'dance', new, ['test'], summaries=new_summaries)
    switched = added.logits(head.memory_logits, head.memory,
                            head.memory_summaries).argmax(1) == 3
    right = head.memory_correct
    assert 0 < switched[right].sum() <= np.ceil(ABSORBED * right.sum())
    a_wrong = replace(head, memory_correct=np.arange(90) >= 30)  # memory: 30 per class, in order
    assert enrol(a_wrong, 'd', 'dance', new, ['test'],
                 summaries=new_summaries).enrolled[0].offset < added.enrolled[0].offset
    back = OpenSetHead.from_json(head.to_json(), CLASSES, 16)
    np.testing.assert_array_equal(back.memory_correct, head.memory_correct)
    np.testing.assert_allclose(back.memory_logits, head.memory_logits, atol=1e-4)
    assert back.summary == 'posture+motion' and back.mahalanobis_gain == MAHALANOBIS_GAIN
    old = head.to_json()
    for key in ('summary', 'memory_correct', 'memory_logits', 'mahalanobis_gain'):
        del old[key]
    older = OpenSetHead.from_json(old, CLASSES, 16)   # a head from before: posture only
    assert older.summary == 'posture' and older.mahalanobis_gain == 1.0
    assert enrol(older, 'd', 'dance', new, ['test'],
                 summaries=new_summaries).enrolled[0].offset >= 0.0


def test_enrolled_class_wins_near_its_prototype_and_leaves_base_ratios_alone():
    rng = np.random.default_rng(3)
    e, z, y = clusters(rng)
    head = fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0, score='prototype')
    new = np.eye(16)[7] * 3.0 + 0.15 * rng.normal(size=(20, 16))
    new_logits = rng.normal(size=(20, 3))
    added = enrol(head, 'd', 'dance', new[:5], ['test'], ['boogie'])
    assert added.labels == CLASSES + ['d'] and head.labels == CLASSES
    logits = added.logits(np.concatenate([z, new_logits]), np.concatenate([e, new]))
    assert logits.shape == (len(y) + 20, 4)
    assert (logits[len(y):].argmax(1) == 3).all()
    kept = logits[:len(y)].argmax(1) == z.argmax(1)
    assert np.mean(~kept[z.argmax(1) == y]) <= 2 * ABSORBED  # the offset's budget (+ noise)
    np.testing.assert_allclose(logits[:len(y), :3], z)
    assert added.accepted(logits[len(y):], new).mean() >= 0.8


@pytest.mark.parametrize('label, reason', [('', 'label is empty'), (' a ', "'a' already exists"),
                                           ('unknown', 'already exists')])
def test_enrol_refuses_bad_labels(label, reason):
    head = OpenSetHead(CLASSES, np.eye(3, 4), np.ones(3))
    with pytest.raises(ValueError, match=reason):
        enrol(head, label, 'verb', np.ones((3, 4)), [])


def test_enrol_refuses_too_few_windows():
    head = OpenSetHead(CLASSES, np.eye(3, 4), np.ones(3))
    with pytest.raises(ValueError, match='2 example windows, need at least 3'):
        enrol(head, 'd', 'verb', np.ones((2, 4)), [], min_windows=3)


def test_json_round_trip_keeps_the_head_and_checks_it():
    rng = np.random.default_rng(4)
    e, z, y = clusters(rng)
    head = fit_open_set(z, e, y, CLASSES, np.arange(len(y)) % 2 == 0)
    head = enrol(head, 'd', 'dance', e[:3] + 1.0, ['clip.npz (3 windows)'], ['boogie'])
    back = OpenSetHead.from_json(head.to_json(), CLASSES, 16)
    assert back.labels == head.labels and back.score == head.score
    assert back.enrolled[0].verb == 'dance' and back.enrolled[0].synonyms == ('boogie',)
    assert back.enrolled[0].provenance == ['clip.npz (3 windows)']
    np.testing.assert_allclose(back.scores(z, e), head.scores(z, e), atol=1e-3)
    with pytest.raises(ValueError, match='differ from the model classes'):
        OpenSetHead.from_json(head.to_json(), ['a', 'b', 'x'], 16)
    with pytest.raises(ValueError, match='do not fit 3 classes of a 8-d embedding'):
        OpenSetHead.from_json(head.to_json(), CLASSES, 8)
    with pytest.raises(ValueError, match='malformed'):
        OpenSetHead.from_json({'prototypes': []}, CLASSES, 16)


def test_open_set_metrics_count_rejections_and_accuracy():
    m = open_set_metrics([3.0, 2.0, 0.5, 4.0], [True, True, True, False], [0.0, 2.5], 1.0)
    assert m['unknown_rejected'] == 0.5 and m['known_rejected'] == 0.25
    assert m['known_accuracy_closed'] == 0.75 and m['known_accuracy_open'] == 0.5
    assert m['auroc'] == 0.75
