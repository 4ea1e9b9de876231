"""Tests of the OpenPose, bimacs and rosbag2 readers and the dataset layout, on files made here."""
import json

import numpy as np
import pytest

from avar_ros.core.data.bimacs import read_bimacs_take, read_ground_truth
from avar_ros.core.data.dataset import load_dataset, read_manifest, write_dataset
from avar_ros.core.data.openpose import read_openpose_dir, read_openpose_frame
from avar_ros.core.data.readers import load_recording, recording_kind
from avar_ros.core.data.rosbag import message_definition, read_bag, write_bag
from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence, Utterance
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.skeleton.body25 import BODY_25, JOINT_INDEX as J


def _person(rng, width):
    values = rng.uniform(1, 100, (25, width))
    values[:, -1] = rng.uniform(0.3, 0.9, 25)
    values[J['LHeel']] = 0.0  # not detected
    return values


def _write_openpose(directory, count, people=2, three_d=True, seed=0):
    """Write `count` OpenPose frames; return the (frame, person, 25, 4) joints written."""
    rng = np.random.default_rng(seed)
    directory.mkdir(exist_ok=True)
    written = []
    for i in range(count):
        entries, joints = [], []
        for p in range(people):
            kp3 = _person(rng, 4)
            entry = {'person_id': [-1], 'pose_keypoints_2d': _person(rng, 3).ravel().tolist(),
                     'pose_keypoints_3d': kp3.ravel().tolist() if three_d else []}
            entries.append(entry)
            joints.append(kp3 if three_d else None)
        (directory / f'kitchen_{i:012d}_keypoints.json').write_text(
            json.dumps({'version': 1.3, 'people': entries}))
        written.append(joints)
    return written


def test_openpose_dir_reads_3d_people_in_frame_order(tmp_path):
    written = _write_openpose(tmp_path / 'op', 12)
    seq = read_openpose_dir(tmp_path / 'op', fps=15.0, unit_scale=0.001)
    assert seq.is_3d and len(seq) == 12 and not seq.skipped
    assert np.allclose(np.diff(seq.stamps), 1 / 15)
    assert seq.frames[3].shape == (2, 25, 4)
    expected = written[3][1].copy()
    expected[:, :3] *= 0.001
    assert np.allclose(seq.frames[3][1], expected, atol=1e-6)
    assert not seq.frames[3][1, J['LHeel']].any()


def test_openpose_dir_reads_2d_with_zero_depth(tmp_path):
    _write_openpose(tmp_path / 'op', 3, three_d=False)
    seq = read_openpose_dir(tmp_path / 'op')
    assert not seq.is_3d
    assert np.all(seq.frames[0][..., 2] == 0) and seq.frames[0][..., 0].max() > 1


def test_openpose_stamps_file_and_missing_frame_numbers(tmp_path):
    _write_openpose(tmp_path / 'op', 5)
    (tmp_path / 'op' / 'kitchen_000000000002_keypoints.json').unlink()
    gaps = read_openpose_dir(tmp_path / 'op', fps=10.0)
    assert np.allclose(gaps.stamps, [0.0, 0.1, 0.3, 0.4])
    (tmp_path / 'stamps.txt').write_text('# capture times\n5.0\n5.05\n5.2\n5.25\n')
    timed = read_openpose_dir(tmp_path / 'op', stamps=tmp_path / 'stamps.txt')
    assert np.allclose(timed.stamps, [5.0, 5.05, 5.2, 5.25])
    (tmp_path / 'short.txt').write_text('1.0\n')
    with pytest.raises(ValueError, match='1 stamps for 4 frames'):
        read_openpose_dir(tmp_path / 'op', stamps=tmp_path / 'short.txt')


@pytest.mark.parametrize('content, problem', [
    ('{"people": [', 'not readable JSON'),
    ('{"version": 1.3}', 'people'),
    ('{"people": [{"pose_keypoints_3d": [1, 2, 3]}]}', 'has 3 values, expected 100'),
], ids=['truncated', 'no-people', 'wrong-count'])
def test_malformed_openpose_frame_names_file_and_problem(tmp_path, content, problem):
    path = tmp_path / 'bad_000000000000_keypoints.json'
    path.write_text(content)
    with pytest.raises(ValueError, match=problem) as err:
        read_openpose_frame(path)
    assert str(path) in str(err.value)


def test_partly_broken_openpose_dir_keeps_good_frames_and_reports_bad(tmp_path):
    _write_openpose(tmp_path / 'op', 6)
    bad = tmp_path / 'op' / 'kitchen_000000000004_keypoints.json'
    bad.write_text('{"people": [')
    seq = read_openpose_dir(tmp_path / 'op')
    assert len(seq) == 5
    assert [path for path, _ in seq.skipped] == [str(bad)]
    with pytest.raises(ValueError, match='kitchen_000000000004'):
        read_openpose_dir(tmp_path / 'op', strict=True)


def test_empty_or_all_broken_openpose_dir_is_refused(tmp_path):
    (tmp_path / 'empty').mkdir()
    with pytest.raises(ValueError, match='no OpenPose'):
        read_openpose_dir(tmp_path / 'empty')
    (tmp_path / 'empty' / 'a_0.json').write_text('[]')
    with pytest.raises(ValueError, match='none of 1 files'):
        read_openpose_dir(tmp_path / 'empty')


def _write_bimacs(take, count, seed=0):
    rng = np.random.default_rng(seed)
    (take / 'body_pose').mkdir(parents=True)
    for i in range(count):  # frame numbers not zero-padded
        person = {name: {'confidence': float(rng.uniform(0.2, 0.9)), 'label': name,
                         'x': float(rng.uniform(0, 640)), 'y': float(rng.uniform(0, 480))}
                  for name in BODY_25.joints if name != 'RHeel'}
        (take / 'body_pose' / f'frame_{i}.json').write_text(json.dumps([person]))


def test_bimacs_take_in_natural_order_with_ground_truth(tmp_path):
    take = tmp_path / 'take_0'
    _write_bimacs(take, 12)
    (take / 'ground_truth.json').write_text(json.dumps(
        {'right_hand': [0, None, 3, 7, 8, 13, 11], 'left_hand': [0, 5, 11]}))
    seq = read_bimacs_take(take, fps=15.0)
    assert len(seq) == 12 and not seq.is_3d
    assert np.allclose(seq.stamps, np.arange(12) / 15)
    first = json.loads((take / 'body_pose' / 'frame_10.json').read_text())[0]
    assert seq.frames[10][0, J['Nose'], 0] == pytest.approx(first['Nose']['x'])
    assert seq.frames[10][0, J['RHeel'], 3] == 0
    assert list(seq.labels) == [NO_LABEL] * 3 + ['cut'] * 5 + ['wipe'] * 4
    left = read_bimacs_take(take, hand='left_hand')
    assert set(left.labels) == {'hold'}
    named = read_bimacs_take(take, activity='cut')
    assert set(named.labels) == {'cut'}


@pytest.mark.parametrize('truth, problem', [
    ({'right_hand': [0, 1]}, 'odd length'),
    ({'right_hand': [5, 1, 3]}, 'not increasing'),
    ({'right_hand': [0, 99, 3]}, 'unknown action id 99'),
    ({'left_hand': [0, 1, 3]}, 'right_hand'),
], ids=['even', 'decreasing', 'unknown-id', 'no-hand'])
def test_malformed_ground_truth_is_refused_with_reason(tmp_path, truth, problem):
    path = tmp_path / 'gt.json'
    path.write_text(json.dumps(truth))
    with pytest.raises(ValueError, match=problem):
        read_ground_truth(path)


def test_partly_broken_bimacs_take_reports_bad_frames(tmp_path):
    take = tmp_path / 'take_1'
    _write_bimacs(take, 5)
    (take / 'body_pose' / 'frame_2.json').write_text('[{"Banana": {}}]')
    seq = read_bimacs_take(take)
    assert len(seq) == 4 and np.allclose(seq.stamps * 30, [0, 1, 3, 4])
    assert seq.skipped[0][0].endswith('frame_2.json') and 'BODY_25' in seq.skipped[0][1]


def _session_like():
    clip = generate_clip('stir', 3, duration=2.0)
    clip.labels[:5] = NO_LABEL
    clip.utterances = [Utterance(0.5, 1.2, 'let me give the sauce a stir', 'stir', 0.9),
                       Utterance(1.3, 1.8, 'hello robot', None, 1.0)]
    return clip


def test_message_definition_concatenates_dependencies_as_rosbag2():
    text = message_definition('avar_msgs/msg/SkeletonArray')
    for dependency in ('std_msgs/Header', 'builtin_interfaces/Time', 'avar_msgs/Skeleton',
                       'avar_msgs/Keypoint'):
        assert f'\nMSG: {dependency}\n' in text
    assert text.count('=' * 80) == 4


def test_bag_round_trip_message_by_message(tmp_path):
    original = _session_like()
    path = write_bag(tmp_path / 'session.mcap', original)
    back = read_bag(path)
    assert len(back) == len(original) and back.is_3d
    assert np.allclose(back.stamps, original.stamps, atol=1e-9)
    for a, b, ia, ib in zip(original.frames, back.frames, original.person_ids, back.person_ids):
        assert np.array_equal(a, b) and np.array_equal(ia, ib)
    assert list(back.labels) == list(original.labels)
    assert [u.text for u in back.utterances] == [u.text for u in original.utterances]
    for a, b in zip(back.utterances, original.utterances):
        assert (a.start, a.end, a.confidence) == pytest.approx((b.start, b.end, b.confidence))


def test_bag_reader_refuses_garbage_naming_the_file(tmp_path):
    path = tmp_path / 'broken.mcap'
    path.write_bytes(b'\x89MCAP0\r\nnot really')
    with pytest.raises(ValueError, match='broken.mcap'):
        read_bag(path)


def test_load_recording_dispatches_on_the_format(tmp_path):
    _write_openpose(tmp_path / 'op', 2)
    _write_bimacs(tmp_path / 'take', 2)
    clip = _session_like()
    clip.save(tmp_path / 'clip.npz')
    write_bag(tmp_path / 'clip.mcap', clip)
    kinds = {p: recording_kind(tmp_path / p) for p in ('op', 'take', 'clip.npz', 'clip.mcap')}
    assert kinds == {'op': 'openpose', 'take': 'bimacs', 'clip.npz': 'npz', 'clip.mcap': 'mcap'}
    assert all(isinstance(load_recording(tmp_path / p), SkeletonSequence) for p in kinds)
    with pytest.raises(ValueError, match='not a recording'):
        load_recording(tmp_path / 'nothing.txt')


def test_dataset_round_trip_with_manifest(tmp_path):
    clips = [generate_clip(label, seed, fps=fps, duration=1.0)
             for seed, (label, fps) in enumerate([('cut', 30.0), ('wipe', 15.0), ('cut', 15.0)])]
    write_dataset(tmp_path / 'ds', clips, classes=['cut', 'wipe', 'mix'])
    manifest = read_manifest(tmp_path / 'ds')
    assert manifest['classes'] == ['cut', 'wipe', 'mix'] and manifest['synthetic'] is True
    assert [e['label'] for e in manifest['files']] == ['cut', 'wipe', 'cut']
    assert [e['fps'] for e in manifest['files']] == pytest.approx([30, 15, 15], abs=0.5)
    assert all((tmp_path / 'ds' / e['file']).parent.name == e['label']
               for e in manifest['files'])
    loaded = load_dataset(tmp_path / 'ds')
    assert [len(s) for s in loaded] == [len(c) for c in clips]
    assert len(load_dataset(tmp_path / 'ds', labels=['wipe'])) == 1


def test_dataset_with_missing_file_or_manifest_is_refused(tmp_path):
    write_dataset(tmp_path / 'ds', [generate_clip('peel', 0, duration=1.0)])
    with pytest.raises(ValueError, match='manifest'):
        read_manifest(tmp_path)
    (tmp_path / 'ds' / 'peel' / 'peel_00000.npz').unlink()
    with pytest.raises(ValueError, match='peel_00000.npz'):
        load_dataset(tmp_path / 'ds')
