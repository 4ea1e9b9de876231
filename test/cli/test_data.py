"""`avar data ...` commands end to end on small outputs."""
import json

import numpy as np

from avar_ros.cli.main import main
from avar_ros.core.data.dataset import load_dataset, read_manifest
from avar_ros.core.data.readers import load_recording


def test_generate_writes_a_mixed_fps_synthetic_dataset(tmp_path, capsys):
    assert main(['data', 'generate', '--out', str(tmp_path / 'ds'), '--clips-per-class', '2',
                 '--seed', '3', '--duration', '1.0', '--activities', 'cut', 'mix']) == 0
    manifest = read_manifest(tmp_path / 'ds')
    assert manifest['synthetic'] and manifest['classes'] == ['cut', 'mix']
    assert sorted(round(e['fps']) for e in manifest['files']) == [15, 15, 30, 30]
    assert main(['data', 'info', str(tmp_path / 'ds')]) == 0
    assert 'cut 2, mix 2' in capsys.readouterr().out


def test_session_to_bag_and_convert_to_dataset(tmp_path, capsys):
    bag = tmp_path / 'session.mcap'
    assert main(['data', 'session', '--out', str(bag), '--seed', '1', '--segments', '2',
                 '--segment-duration', '3', '3']) == 0
    recording = load_recording(bag)
    assert len(recording) > 150 and recording.labels is not None
    assert main(['data', 'convert', str(bag), '--out', str(tmp_path / 'ds')]) == 0
    clips = load_dataset(tmp_path / 'ds')
    assert len(clips) == 2 and all(len(set(c.labels)) == 1 for c in clips)
    assert main(['data', 'info', str(bag)]) == 0
    assert 'frame labels' in capsys.readouterr().out


def test_convert_openpose_dir_with_label_reports_skipped_files(tmp_path, capsys):
    directory = tmp_path / 'op'
    directory.mkdir()
    person = np.zeros((25, 4))
    person[:, 3] = 0.8
    for i in range(4):
        (directory / f'take_{i:012d}_keypoints.json').write_text(json.dumps(
            {'version': 1.3, 'people': [{'person_id': [-1],
                                         'pose_keypoints_3d': person.ravel().tolist()}]}))
    (directory / 'take_000000000004_keypoints.json').write_text('{')
    assert main(['data', 'convert', str(directory), '--out', str(tmp_path / 'cut.npz'),
                 '--label', 'cut', '--fps', '15']) == 0
    assert 'skipped' in capsys.readouterr().out
    sequence = load_recording(tmp_path / 'cut.npz')
    assert len(sequence) == 4 and set(sequence.labels) == {'cut'}


def test_bad_input_is_an_error_not_a_traceback(tmp_path, capsys):
    assert main(['data', 'info', str(tmp_path / 'nothing')]) == 2
    assert 'not a recording' in capsys.readouterr().err
