"""Scoring of pipeline runs against ground truth."""
import math

import numpy as np

from avar_ros.core.scoring import accuracy, latency_summary, window_truth


def test_window_truth_is_the_majority_of_frames_inside_the_window():
    stamps = np.arange(10) * 0.1
    labels = ['cut'] * 4 + [''] * 2 + ['stir'] * 4
    assert window_truth(stamps, labels, 0.0, 0.35) == 'cut'
    assert window_truth(stamps, labels, 0.3, 0.9) == 'stir'
    assert window_truth(stamps, labels, 0.41, 0.55) == ''
    assert window_truth(stamps, labels, 5.0, 6.0) == ''


def test_accuracy_ignores_windows_between_activities():
    assert accuracy(['cut', 'stir', 'mix'], ['cut', '', 'wipe']) == 0.5
    assert math.isnan(accuracy(['cut'], ['']))


def test_latency_summary_in_milliseconds():
    summary = latency_summary([0.001] * 99 + [0.1])
    assert summary['median_ms'] == 1.0 and summary['max_ms'] == 100.0
    assert 1.0 < summary['p99_ms'] <= 100.0
