"""`avar train vision` and `avar evaluate vision` end to end on a tiny SYNTHETIC dataset."""
import json

import pytest

from avar_ros.cli.main import main
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.vision.model_file import load_model


@pytest.fixture(scope='module')
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp('data')
    write_dataset(root, [generate_clip(label, seed=i * 3 + k, duration=3.0)
                         for i in range(4) for k, label in enumerate(('sweep', 'cut', 'roll'))])
    return root


def test_train_then_evaluate_reproduces_the_recorded_test_figures(dataset, tmp_path, capsys):
    model = tmp_path / 'vision_tiny.npz'
    assert main(['train', 'vision', '--data', str(dataset), '--conf', 'conf1', '--epochs', '2',
                 '--threads', '1', '--split', 'clips', '--out', str(model),
                 '--figures', str(tmp_path / 'fig')]) == 0
    assert {p.name for p in (tmp_path / 'fig').iterdir()} == {
        'curves.png', 'confusion.png', 'tsne.png'}
    loaded = load_model(model)
    assert loaded.classes == ['sweep', 'cut', 'roll'] and loaded.info['data']['synthetic']
    capsys.readouterr()
    assert main(['evaluate', 'vision', '--model', str(model), '--data', str(dataset)]) == 0
    printed = capsys.readouterr().out
    recorded = json.loads(model.with_suffix('.json').read_text())['info']['test']
    assert f"accuracy {recorded['accuracy']:.1%}" in printed and 'SYNTHETIC' in printed


def test_few_clips_are_split_in_time_and_have_no_test_split(dataset, tmp_path, capsys):
    model = tmp_path / 'vision_time.npz'
    assert main(['train', 'vision', '--data', str(dataset), '--epochs', '1', '--out', str(model),
                 '--figures', str(tmp_path / 'fig')]) == 0
    assert 'validation split (the later part of each clip' in capsys.readouterr().out
    loaded = load_model(model)
    assert loaded.info['options']['split'] == 'time' and loaded.info['test'] == {}
    assert main(['evaluate', 'vision', '--model', str(model), '--data', str(dataset)]) == 2
    assert 'no test split' in capsys.readouterr().err


def test_evaluate_refuses_a_missing_model(dataset, tmp_path, capsys):
    assert main(['evaluate', 'vision', '--model', str(tmp_path / 'no.npz'),
                 '--data', str(dataset)]) == 2
    assert 'file missing' in capsys.readouterr().err
