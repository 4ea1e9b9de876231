"""Marker geometry: undetected joints and their bones left out, text, colours, up axis."""
import numpy as np
import pytest

from avar_ros.core.skeleton.body25 import JOINT_INDEX
from avar_ros.core.visualization.markers import (activity_colour, activity_text,
                                                 NO_ACTIVITY_COLOUR, PALETTE, skeleton_drawing)

CLASSES = ('sweep', 'wipe', 'cut', 'stir')


def skeleton(missing=()):
    joints = np.zeros((25, 4))
    joints[:, 0] = np.arange(25) * 0.1
    joints[:, 1] = 1.0
    joints[:, 2] = 2.0
    joints[:, 3] = 0.9
    joints[list(missing)] = 0.0
    return joints


def test_a_missing_wrist_drops_one_joint_and_its_one_bone():
    drawing = skeleton_drawing(skeleton([JOINT_INDEX['RWrist']]))
    assert drawing.joints.shape == (24, 3) and drawing.bones.shape == (2 * 23, 3)
    assert not np.any(np.all(drawing.bones == 0.0, axis=1))


def test_a_missing_neck_drops_the_four_bones_that_touch_it():
    drawing = skeleton_drawing(skeleton([JOINT_INDEX['Neck']]))
    assert drawing.bones.shape == (2 * (24 - 4), 3)  # 1-8, 1-2, 1-5, 1-0


def test_nobody_detected_draws_nothing_and_bad_input_is_refused():
    assert skeleton_drawing(np.zeros((25, 4))) is None
    with pytest.raises(ValueError, match='shape'):
        skeleton_drawing(np.zeros((18, 4)))
    bad = skeleton()
    bad[3, 0] = np.nan
    with pytest.raises(ValueError, match='NaN'):
        skeleton_drawing(bad)
    with pytest.raises(ValueError, match='up must be one of'):
        skeleton_drawing(skeleton(), up='north')


def test_text_sits_above_the_mean_of_the_head_joints_along_up():
    joints = skeleton()
    head = joints[[0, 15, 16, 17, 18, 1], :3].mean(axis=0)
    np.testing.assert_allclose(skeleton_drawing(joints, up='+z', text_offset=0.5).text_anchor,
                               head + (0, 0, 0.5))
    no_head = skeleton([0, 1, 15, 16, 17, 18])
    np.testing.assert_allclose(skeleton_drawing(no_head, text_offset=0.0).text_anchor,
                               no_head[no_head[:, 3] > 0, :3].mean(axis=0))


def test_pixels_are_scaled_to_metres():
    joints = skeleton()
    np.testing.assert_allclose(skeleton_drawing(joints, scale=0.001).joints,
                               joints[:, :3] * 0.001)


def test_text_and_colours():
    assert activity_text('stir', 0.8249) == 'stir 0.82'
    assert activity_text('unknown', 0.31) == 'unknown'
    assert activity_colour('stir', CLASSES) == PALETTE[3]
    assert activity_colour('unknown', CLASSES) == activity_colour(None, CLASSES) \
        == NO_ACTIVITY_COLOUR
    enrolled = activity_colour('knead', CLASSES)
    assert enrolled in PALETTE and enrolled == activity_colour('knead', CLASSES[::-1])
