"""`avar train fusion` end to end on a tiny synthetic dataset and an untrained vision model."""
import json
from dataclasses import asdict

import numpy as np

from avar_ros.cli.main import main
from avar_ros.core.activities import load_activities
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.fusion.model import FusionModel
from avar_ros.core.vision.config import parameter_shapes, resolve_config
from avar_ros.core.vision.model_file import save_model, VisionModel
from avar_ros.core.vision.train import TrainOptions

LABELS = [a.label for a in load_activities()]


def random_vision_model(path, data_root):
    """A vision model file with random weights that records `data_root` as its dataset."""
    config = resolve_config('conf1')
    rng = np.random.default_rng(0)
    weights = {name: rng.normal(0, 0.1, shape).astype(np.float32)
               for name, shape in parameter_shapes(config, len(LABELS)).items()}
    for name in weights:
        if name.endswith(('running_var', 'weight')) and weights[name].ndim == 1:
            weights[name] = np.abs(weights[name]) + 1.0
    options = TrainOptions(conf='conf1', window_duration=2.0, train_hop=1.0, min_frames=8)
    save_model(path, VisionModel(config, LABELS, options.n_frames, options.window_duration,
                                 options.window_duration, True, np.zeros(9, np.float32),
                                 np.ones(9, np.float32), weights,
                                 {'options': asdict(options), 'data': {'root': str(data_root)}}))


def test_train_fusion_writes_a_loadable_model_and_figure(tmp_path, capsys):
    clips = [generate_clip(label, seed=10 * i + j, duration=3.0)
             for j, label in enumerate(LABELS) for i in range(3)]
    write_dataset(tmp_path / 'data', clips)
    random_vision_model(tmp_path / 'vision.npz', tmp_path / 'data')
    out = tmp_path / 'fusion.npz'
    assert main(['train', 'fusion', '--vision-model', str(tmp_path / 'vision.npz'),
                 '--output', str(out), '--figure', str(tmp_path / 'fusion.png'),
                 '--json', str(tmp_path / 'figures.json'), '--epochs', '5']) == 0
    printed = capsys.readouterr().out
    assert 'SYNTHETIC skeletons + synthetic speech' in printed and 'fused (trained)' in printed
    model = FusionModel.load(out, LABELS, LABELS)
    assert model.info['trained'] and model.info['data']['synthetic']
    assert set(model.info['test']) == {'vision alone', 'audio alone', 'fused, unit weights',
                                       'fused, confidence ignored', 'fused (trained)'}
    assert model.info['unsure'] == 0.3 and 'unsure' in model.info['test_by_kind']
    assert (tmp_path / 'fusion.png').stat().st_size > 5000
    figures = json.loads((tmp_path / 'figures.json').read_text())
    assert len(figures['loss']) == 5


def test_train_fusion_refuses_json_that_would_overwrite_the_model(tmp_path, capsys):
    assert main(['train', 'fusion', '--output', str(tmp_path / 'f.npz'),
                 '--json', str(tmp_path / 'f.json')]) == 2
    assert "overwrite the model's own .json" in capsys.readouterr().err


def test_train_fusion_refuses_a_dataset_with_other_classes(tmp_path, capsys):
    write_dataset(tmp_path / 'data', [generate_clip(label, seed=i, duration=3.0)
                                      for i, label in enumerate(LABELS[:3])])
    random_vision_model(tmp_path / 'vision.npz', tmp_path / 'data')
    assert main(['train', 'fusion', '--vision-model', str(tmp_path / 'vision.npz'),
                 '--output', str(tmp_path / 'fusion.npz')]) == 2
    assert 'other classes than the vision model' in capsys.readouterr().err
    assert not (tmp_path / 'fusion.npz').exists()
