"""Training: split, augmentation, determinism, and a short run on synthetic clips that learns."""
from dataclasses import replace

import numpy as np
import pytest
from vision_helpers import training_windows

from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.vision.features import fine_length
from avar_ros.core.vision.train import (balance_augment, dataset_windows,
                                        derive_timing, metrics, speed_variants, split_clips,
                                        split_mode, stopping_windows, time_parts, train,
                                        TrainOptions, VAL_FRACTION, WindowData, window_nose)

CLASSES = ['sweep', 'cut', 'roll']


@pytest.fixture(scope='module')
def windows():
    """Synthetic clips of three activities, refined and windowed as for training."""
    return training_windows(CLASSES, 12, 4.0, 10)


def test_timing_follows_the_clips_when_they_are_short():
    long_clips = [generate_clip('cut', seed=s, duration=6.0, fps=30.0) for s in range(5)]
    short = [generate_clip('cut', seed=s, duration=1.6, fps=5.0) for s in range(5)]
    by_clip = TrainOptions(split='clips')
    assert derive_timing(long_clips, by_clip).window_duration == 2.0
    timed = derive_timing(short, by_clip)
    assert timed.window_duration == pytest.approx(0.5 * 1.6, abs=0.21)
    assert timed.min_frames == 3 and timed.train_hop == pytest.approx(timed.window_duration / 4)
    assert derive_timing(short, TrainOptions(window_duration=1.0)).window_duration == 1.0
    by_time = derive_timing(long_clips, TrainOptions())  # 5 clips: split by time
    assert by_time.split == 'time'
    assert by_time.window_duration == pytest.approx(0.8 * VAL_FRACTION * 6.0, abs=0.05)
    assert derive_timing(short, TrainOptions()).window_duration == 0.5
    assert derive_timing(long_clips, by_clip).mirror == 0.5
    assert by_time.mirror == 0.0  # few recordings: their classes may differ by side
    assert derive_timing(long_clips, TrainOptions(mirror=0.25)).mirror == 0.25
    assert by_time.limb_dropout == 0.05  # few recordings: few occlusions of their own
    assert derive_timing(long_clips, by_clip).limb_dropout == 0.0
    assert derive_timing(long_clips, TrainOptions(limb_dropout=0.2)).limb_dropout == 0.2


def test_early_stopping_sees_a_seeded_draw_of_at_most_stop_windows():
    np.testing.assert_array_equal(stopping_windows(400, 600, 0), np.arange(400))
    np.testing.assert_array_equal(stopping_windows(1881, 0, 0), np.arange(1881))
    drawn = stopping_windows(1881, 600, 3)
    assert len(drawn) == 600 == len(set(drawn)) and np.all(np.diff(drawn) > 0)
    np.testing.assert_array_equal(drawn, stopping_windows(1881, 600, 3))
    assert not np.array_equal(drawn, stopping_windows(1881, 600, 4))


def test_few_clips_per_class_are_split_in_time():
    clips = [generate_clip(label, seed=s, duration=8.0, fps=15.0)
             for s in range(3) for label in CLASSES]
    assert split_mode(clips) == 'time' and split_mode(clips * 4) == 'clips'
    with pytest.raises(ValueError, match='split must be one of'):
        split_mode(clips, 'window')
    early, later = time_parts(clips[0])
    assert len(early) + len(later) == len(clips[0])
    assert later.stamps[0] - clips[0].stamps[0] == pytest.approx(
        (1 - VAL_FRACTION) * clips[0].duration, abs=0.1)
    options = derive_timing(clips, TrainOptions(n_frames=10))
    data = dataset_windows(clips, CLASSES, options, speed_variants(options))
    assert set(data.split) == {0, 1}  # both parts with speed variants (a refit trains on both)
    assert set(data.speeds[data.split == 1]) == set(data.speeds[data.split == 0])
    for clip in range(len(clips)):  # the parts' windows keep the clip's index
        assert set(data.labels[data.clips == clip]) == {data.clip_labels[clip]}
    assert np.array_equal(data.window_split(seed=5), data.split)


def test_time_split_refits_on_training_and_validation_windows_for_the_chosen_epochs():
    clips = [generate_clip(label, seed=s, duration=6.0, fps=15.0)
             for s in range(3) for label in CLASSES]
    options = derive_timing(clips, TrainOptions(epochs=3, patience=3, epoch_windows=64,
                                                refit='auto'))
    data = dataset_windows(clips, CLASSES, options, speed_variants(options))
    refit = train(data, CLASSES, options, progress=False)
    info = refit.model.info
    assert info['refit'] and info['windows']['train'] == int(np.sum(data.split <= 1))
    assert len(refit.trainer.history['val_loss']) == info['best_epoch'] + 1
    plain = train(data, CLASSES, replace(options, refit='off'), progress=False)
    assert not plain.model.info['refit']
    assert plain.model.info['windows']['train'] == int(np.sum(data.split == 0))
    assert refit.val_metrics == plain.val_metrics  # validation is the first run's
    assert not all(np.array_equal(refit.model.weights[k], plain.model.weights[k])
                   for k in plain.model.weights)
    assert all(np.array_equal(refit.before_refit.weights[k], plain.model.weights[k])
               for k in plain.model.weights) and plain.before_refit is None
    with pytest.raises(ValueError, match='refit must be'):
        train(data, CLASSES, replace(options, refit='yes'), progress=False)


def test_clips_become_labelled_windows_of_the_window_duration(windows):
    assert sorted(set(windows.speeds)) == pytest.approx([1 / 1.2, 1.0, 1.2])
    windows = windows.subset(windows.speeds == 1.0)
    assert windows.joints.shape[1:] == (fine_length(10), 25, 4)  # the grid features low-pass
    assert set(windows.labels) == {0, 1, 2}
    span = windows.stamps[:, -1] - windows.stamps[:, 0]  # dropped frames shorten some windows
    assert np.all(span <= 2.0 + 1e-3) and np.median(span) > 1.9
    for clip in np.unique(windows.clips):  # a synthetic clip shows one activity
        assert np.all(windows.labels[windows.clips == clip] == windows.clip_labels[clip])


def test_split_is_stratified_by_clip_seeded_and_about_70_20_10():
    labels = np.repeat(np.arange(4), 20)
    split = split_clips(labels, seed=3)
    for label in range(4):
        assert np.bincount(split[labels == label], minlength=3).tolist() == [14, 4, 2]
    np.testing.assert_array_equal(split, split_clips(labels, seed=3))
    assert not np.array_equal(split, split_clips(labels, seed=4))


def test_augmentation_copies_minority_classes_translated_by_a_nose_offset():
    rng = np.random.default_rng(0)
    joints = rng.normal(0, 0.1, (60, 4, 25, 4)).astype(np.float32)
    joints[..., 3] = 1.0
    labels = np.array([0] * 50 + [1] * 10)
    data = WindowData(np.tile(np.linspace(0, 1, 4), (60, 1)), joints, labels, np.arange(60),
                      labels, np.ones(60))
    out = balance_augment(data, np.random.default_rng(1))
    added = out.labels[60:]
    assert np.sum(added == 0) == 0  # the largest class has threshold 1: never copied
    assert 5 <= np.sum(added == 1) <= 10  # threshold 10/50: about 80 % of class 1 copied
    copies = out.joints[60:]
    offsets = copies[..., :3] - joints[out.clips[60:]][..., :3]
    assert np.allclose(offsets, offsets[:, :1, :1])  # a whole-window translation
    assert not np.allclose(window_nose(copies), window_nose(joints[out.clips[60:]]))


def test_metrics_count_accuracy_top3_and_confusion():
    p = np.array([[0.6, 0.3, 0.1, 0.0], [0.1, 0.2, 0.3, 0.4], [0.4, 0.3, 0.2, 0.1]])
    m = metrics(p, np.array([0, 0, 2]), 4)
    assert m['accuracy'] == pytest.approx(1 / 3)
    assert m['top3_accuracy'] == pytest.approx(2 / 3)
    assert m['confusion'][0] == [1, 0, 0, 1] and m['confusion'][2] == [1, 0, 0, 0]


def test_short_training_run_learns_above_chance(windows):
    options = TrainOptions(conf='conf1', epochs=20, patience=20, batch_size=16, lr=1e-3,
                           threads=1, window_duration=2.0, train_hop=0.5, min_frames=8,
                           epoch_windows=300)
    result = train(windows, CLASSES, options, progress=False)
    held_out = [result.val_metrics, result.test_metrics]  # clips never trained on
    correct = sum(m['accuracy'] * m['windows'] for m in held_out)
    assert correct / sum(m['windows'] for m in held_out) > 0.6  # chance: 1/3
    assert result.trainer.history['train_loss'][-1] < result.trainer.history['train_loss'][0]


def test_training_is_deterministic_given_a_seed(windows):
    options = TrainOptions(conf='conf3', epochs=2, patience=2, threads=1, window_duration=2.0,
                           train_hop=0.5, min_frames=8, epoch_windows=100)
    first = train(windows, CLASSES, options, progress=False).model.weights
    second = train(windows, CLASSES, options, progress=False).model.weights
    assert all(np.array_equal(first[k], second[k]) for k in first)


def test_learning_rate_decays_by_its_factor_every_epoch(windows):
    options = TrainOptions(conf='conf1', epochs=3, patience=3, threads=1, window_duration=2.0,
                           train_hop=0.5, min_frames=8, epoch_windows=32, lr=1e-3, lr_decay=0.5)
    trainer = train(windows, CLASSES, options, progress=False).trainer
    assert len(trainer.history['val_loss']) == 3
    assert trainer.optimiser.param_groups[0]['lr'] == pytest.approx(1e-3 * 0.5 ** 3)


def test_weight_average_is_what_is_kept(windows):
    from avar_ros.core.vision.torch_backend import network_arrays
    from avar_ros.core.vision.train import Trainer
    options = TrainOptions(conf='conf1', epochs=1, patience=1, threads=1, window_duration=2.0,
                           train_hop=0.5, min_frames=8, epoch_windows=64, ema=1.0 - 1e-9)
    initial = network_arrays(Trainer(CLASSES, options).network)
    kept = train(windows, CLASSES, options, progress=False).model.weights
    assert all(np.allclose(kept[k], initial[k], atol=1e-6) for k in initial)  # barely moved
    options.ema = 0.0
    trained = train(windows, CLASSES, options, progress=False).model.weights
    assert not all(np.allclose(trained[k], initial[k], atol=1e-6) for k in initial)
