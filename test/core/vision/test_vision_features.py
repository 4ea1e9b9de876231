"""Anti-aliased resampling, the body frame and the node features, against hand-computed values."""
import numpy as np
import pytest
from vision_helpers import linear_stream

from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.pose.refiner import PoseRefiner
from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX
from avar_ros.core.stamps import NS_PER_S
from avar_ros.core.vision.augment import augment
from avar_ros.core.vision.features import body_frame, fine_length, node_features, resample

WRIST, NECK, MID_HIP = JOINT_INDEX['RWrist'], JOINT_INDEX['Neck'], JOINT_INDEX['MidHip']


def window(seed: int = 0, fps: float = 30.0):
    """Two seconds of a refined synthetic (3D) cut clip."""
    stamps, joints = PoseRefiner().refine_sequence(generate_clip('cut', seed, fps=fps))
    keep = stamps <= stamps[0] + 2 * NS_PER_S  # int ns
    return stamps[keep], joints[keep]


@pytest.mark.parametrize('fps', [15.0, 30.0], ids=['15fps', '30fps'])
def test_resampling_a_linear_motion_is_exact(fps):
    stamps, joints = linear_stream(fps, 2.0)
    times, out = resample(stamps, joints, 10)
    assert times.shape == (fine_length(10),) == (37,) and out.shape == (37, 25, 4)
    np.testing.assert_allclose(times, np.linspace(0, 2.0, 37))
    np.testing.assert_allclose(out[:, 3, 0], 3 + times, atol=1e-4)
    np.testing.assert_allclose(out[:, 3, 1], 0.5 * times, atol=1e-4)
    np.testing.assert_allclose(out[..., 3], 0.9, atol=1e-6)


def still_body(fps: float = 30.0, seconds: float = 2.0):
    """A body standing still (Neck-MidHip 1 unit apart), x = joint index / 7."""
    stamps = np.arange(0.0, seconds + 1e-9, 1.0 / fps)
    joints = np.zeros((len(stamps), 25, 4), np.float32)
    joints[..., 0] = np.arange(25) / 7.0
    joints[..., 3] = 1.0
    return stamps, joints


def test_fast_motion_is_low_passed_in_position_but_keeps_its_energy():
    stamps, joints = still_body()
    joints[:, WRIST, 1] = np.sin(2 * np.pi * 4.0 * stamps)  # 4 Hz; 10 steps in 2 s = 4.5 Hz
    f = node_features(*resample(stamps, joints, 10), False).reshape(10, 25, 9)
    point_sampled = np.sin(2 * np.pi * 4.0 * np.linspace(0, 2, 10))
    assert np.abs(point_sampled).max() > 0.6  # point sampling aliases it into a slow motion
    assert np.abs(f[:, WRIST, 1] - f[:, WRIST, 1].mean()).max() < 0.3
    rms_speed = 2 * np.pi * 4.0 / np.sqrt(2)  # of a unit 4 Hz sine, 17.8 body sizes / s
    step = 2.0 / 36  # of the fine grid; a central difference there has gain sin(x) / x:
    gain = np.sin(2 * np.pi * 4.0 * step) / (2 * np.pi * 4.0 * step)  # 0.71
    np.testing.assert_allclose(f[2:-2, WRIST, 4], gain * rms_speed, rtol=0.1)
    assert np.all(f[:, WRIST, 5] < 1e-3) and np.all(f[:, NECK, 3:] < 1e-3)


def test_constant_velocity_gives_its_speed_and_no_acceleration():
    stamps, joints = still_body()
    joints[:, WRIST, 0] += 0.5 * stamps  # units per second; the body size is 1 unit
    f = node_features(*resample(stamps, joints, 10), False).reshape(10, 25, 9)
    np.testing.assert_allclose(f[:, WRIST, 3], 0.5, atol=1e-3)
    np.testing.assert_allclose(f[:, WRIST, 4:6], 0.0, atol=1e-3)
    np.testing.assert_allclose(f[:, WRIST, 6:], 0.0, atol=1e-2)


def test_features_are_the_same_at_15_and_30_fps():
    f30 = node_features(*resample(*window(3, 30.0), 10), True)
    f15 = node_features(*resample(*window(3, 15.0), 10), True)
    assert np.abs(f30[..., :3] - f15[..., :3]).mean() < 0.05 * np.abs(f30[..., :3]).mean()


def test_integer_nanosecond_stamps_give_the_float_second_result():
    stamps, joints = linear_stream(30.0, 2.0)
    nanoseconds = (10 ** 18 + np.round(stamps * 1e9)).astype(np.int64)
    np.testing.assert_allclose(resample(nanoseconds, joints, 10)[1], resample(stamps, joints,
                                                                              10)[1], atol=1e-5)


def test_resampling_bridges_an_undetected_joint_instead_of_pulling_it_to_zero():
    stamps, joints = linear_stream(10.0, 1.0)
    joints[3:8, 4] = 0.0  # RWrist lost for half a second: OpenPose writes zeros
    times, out = resample(stamps, joints, 11)
    np.testing.assert_allclose(out[:, 4, 0], 4 + times, atol=1e-4)
    assert out[20, 4, 3] < 0.2 and out[0, 4, 3] > 0.7  # t = 0.5 s on the 41-point grid


def test_joint_never_detected_stays_at_zero_with_zero_confidence():
    stamps, joints = linear_stream(30.0, 1.0)
    joints[:, 21] = 0.0
    _, out = resample(stamps, joints, 10)
    assert np.all(out[:, 21] == 0.0)


def test_each_joint_is_interpolated_over_its_own_detected_frames():
    rng = np.random.default_rng(3)
    stamps = np.cumsum(rng.uniform(0.02, 0.2, 40))
    joints = rng.normal(size=(40, 25, 4)).astype(np.float32)
    detected = rng.uniform(size=(40, 25)) > np.linspace(0.0, 0.95, 25)  # dense to sparse
    detected[:, 24] = False
    detected[:, 23] = np.arange(40) == 17        # seen in one frame only
    joints[..., 3] = np.where(detected, 0.9, 0.0)
    times, out = resample(stamps, joints, 12)
    for j in range(23):
        seen = detected[:, j]
        for axis in range(3):  # np.interp holds the end values beyond the detected frames
            expected = np.interp(times, stamps[seen] - stamps[0], joints[seen, j, axis])
            np.testing.assert_allclose(out[:, j, axis], expected, atol=1e-5)
    np.testing.assert_array_equal(out[:, 23, :3], np.broadcast_to(joints[17, 23, :3], (45, 3)))
    assert np.all(out[:, 24, :3] == 0.0)


def rotate_about_vertical(joints, angle):
    """Turn 3D camera-frame joints about the camera's y axis (down) through the body centre."""
    out = joints.copy()
    centre = joints[..., [NECK, MID_HIP], :3].mean((0, 1))
    x, z = joints[..., 0] - centre[0], joints[..., 2] - centre[2]
    out[..., 0] = centre[0] + np.cos(angle) * x - np.sin(angle) * z
    out[..., 2] = centre[2] + np.sin(angle) * x + np.cos(angle) * z
    return out


def test_body_frame_ignores_where_the_body_stands_its_size_and_its_facing():
    _, joints = resample(*window(1), 10)
    moved = joints.copy()
    moved[..., :3] = moved[..., :3] * 1.3 + np.array([0.4, -0.2, 1.0], np.float32)
    moved = rotate_about_vertical(moved, 0.7)
    a, b = body_frame(joints, True)[0], body_frame(moved, True)[0]
    np.testing.assert_allclose(a, b, atol=1e-4)


def test_body_frame_keeps_gravity():
    _, joints = resample(*window(1), 10)
    tilted = joints.copy()  # the whole body turned about the camera's x axis: bending forward
    centre = joints[..., [NECK, MID_HIP], :3].mean((0, 1))
    y, z = joints[..., 1] - centre[1], joints[..., 2] - centre[2]
    tilted[..., 1], tilted[..., 2] = centre[1] + 0.8 * y - 0.6 * z, centre[2] + 0.6 * y + 0.8 * z
    assert np.abs(body_frame(joints, True)[0] - body_frame(tilted, True)[0]).max() > 0.3


def test_2d_pixels_need_no_depth():
    _, joints = resample(*window(2), 10)
    pixels = joints.copy()
    pixels[..., :2] = 600 * joints[..., :2] / np.maximum(joints[..., 2:3], 0.1) + 320
    pixels[..., 2] = 0.0
    positions, _, _ = body_frame(pixels, False)
    torso = np.linalg.norm(positions[:, NECK] - positions[:, MID_HIP], axis=-1)
    np.testing.assert_allclose(torso.mean(), 1.0, rtol=0.01)
    np.testing.assert_allclose(torso, 1.0, rtol=0.1)  # per fine frame, with the pose noise
    assert np.all(positions[..., 2] == 0.0)


def test_centre_does_not_switch_joints_when_mid_hip_is_lost():
    stamps, joints = window(4)
    lost = joints.copy()
    lost[10:20, MID_HIP, 3] = 0.0  # undetected for a third of a second
    full = node_features(*resample(stamps, joints, 10), True).reshape(10, 25, 9)
    gaps = node_features(*resample(stamps, lost, 10), True).reshape(10, 25, 9)
    other = [j for j in range(25) if j != MID_HIP]
    change = np.abs(full - gaps)[:, other]
    assert change[..., :3].max() < 0.02  # positions of the other joints barely move
    assert change[..., 3:6].mean() < 0.1 * np.abs(full[:, other, 3:6]).mean()


def test_batched_windows_give_the_features_of_each_window():
    a, b = resample(*window(6), 10), resample(*window(7), 10)
    batch = node_features(np.stack([a[0], b[0]]), np.stack([a[1], b[1]]), True)
    np.testing.assert_allclose(batch[0], node_features(*a, True), atol=1e-5)
    np.testing.assert_allclose(batch[1], node_features(*b, True), atol=1e-5)


def test_mirroring_swaps_left_and_right_joints():
    _, joints = resample(*window(8), 10)
    rng = np.random.default_rng(0)
    from avar_ros.core.vision.augment import Augmentation
    flipped = augment(joints[None], True, rng, Augmentation(1.0, 0.0, 0.0, 0.0, 0.0))[0]
    index = BODY_25.joint_index
    np.testing.assert_allclose(flipped[:, index['LWrist'], 0], -joints[:, index['RWrist'], 0],
                               atol=1e-5)
    np.testing.assert_allclose(flipped[:, index['LWrist'], 1:], joints[:, index['RWrist'], 1:],
                               atol=1e-5)


def test_limb_dropout_loses_a_limb_from_its_elbow_or_wrist_outwards():
    _, joints = resample(*window(9), 10)
    rng = np.random.default_rng(0)
    from avar_ros.core.vision.augment import Augmentation, LIMBS
    index = BODY_25.joint_index
    batch = np.repeat(joints[None], 400, 0)
    out = augment(batch, True, rng, Augmentation(0.0, 0.0, 0.0, 0.0, 0.0, limb_dropout=0.3))
    absent = out[..., 3].max(1) == 0.0                       # (400, 25)
    assert np.all(absent[:, index['RElbow']] <= absent[:, index['RWrist']])  # outwards only
    assert np.all(absent[:, index['LElbow']] <= absent[:, index['LWrist']])
    assert 0.2 < absent[:, [index['RWrist'], index['LWrist']]].mean() < 0.4  # per limb
    assert 0.05 < absent[:, index['RElbow']].mean() < 0.25    # half of those from the elbow
    limb_joints = {j for limb in LIMBS for j in limb}
    others = [j for j in range(25) if j not in limb_joints]
    assert not absent[:, others].any()  # the window sees every joint
    np.testing.assert_array_equal(out[..., :3][absent[:, None].repeat(out.shape[1], 1)], 0.0)
