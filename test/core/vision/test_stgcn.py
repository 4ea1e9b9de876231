"""ST-GCN anchor: layout of its input, learning, the model file and what refuses it."""
import hashlib
import json

import numpy as np
import pytest
import torch

from avar_ros.core.data.synthetic import generate_clip
from avar_ros.core.skeleton.body25 import JOINT_INDEX
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.model_file import config_path, load_model, save_model
from avar_ros.core.vision.stgcn import (build_stgcn, spatial_adjacency, stgcn_config,
                                        DEFAULT_CONFIG)
from avar_ros.core.vision.train import (clip_windows, speed_variants, train, Trainer,
                                        TrainOptions)

CLASSES = ['sweep', 'cut', 'roll']
TIMING = dict(n_frames=10, window_duration=2.0, train_hop=0.5, min_frames=8)


@pytest.fixture(scope='module')
def windows():
    """SYNTHETIC clips of three activities, 4 per class, windowed as for training."""
    clips = [generate_clip(label, seed=10 * i + k, duration=3.0)
             for i in range(4) for k, label in enumerate(CLASSES)]
    options = TrainOptions(**TIMING)
    return clip_windows(clips, CLASSES, options, speed_variants(options))


@pytest.fixture(scope='module')
def trained(windows, tmp_path_factory):
    """One short --arch stgcn run (1 epoch of 32 windows) and its saved model file."""
    options = TrainOptions(arch='stgcn', epochs=1, patience=1, batch_size=16,
                           epoch_windows=32, **TIMING)
    result = train(windows, CLASSES, options, progress=False)
    path = tmp_path_factory.mktemp('stgcn') / 'stgcn.npz'
    save_model(path, result.model)
    return result, path


def test_adjacency_is_three_column_normalised_subsets_around_the_neck():
    adjacency = spatial_adjacency()
    assert adjacency.shape == (3, 25, 25)
    np.testing.assert_allclose(adjacency.sum((0, 1)), np.ones(25), atol=1e-6)
    neck, nose, wrist = JOINT_INDEX['Neck'], JOINT_INDEX['Nose'], JOINT_INDEX['RWrist']
    assert adjacency[0, neck, neck] > 0
    assert adjacency[1, neck, nose] > 0 and adjacency[2, neck, nose] == 0  # Neck is nearer
    assert adjacency[2, wrist, JOINT_INDEX['RElbow']] > 0  # the wrist is farther out


def test_node_features_reach_the_network_as_channels_time_joints():
    torch.manual_seed(0)
    network = build_stgcn(stgcn_config(), len(CLASSES)).eval()
    nodes = torch.randn(2, 10 * 25, 9)
    grid = nodes.reshape(2, 10, 25, 9).permute(0, 3, 1, 2)  # node t * 25 + j -> [:, :, t, j]
    with torch.no_grad():
        outputs = network(nodes, None)
        expected = network.stgcn(grid)
    assert len(outputs) == 1 and outputs[0].shape == (2, len(CLASSES))
    torch.testing.assert_close(outputs[0], expected)


def test_config_errors_name_the_bad_key():
    with pytest.raises(ValueError, match='strides'):
        stgcn_config({'strides': [1, 2]})
    with pytest.raises(ValueError, match='temporal_kernel'):
        stgcn_config({'temporal_kernel': 4})
    with pytest.raises(ValueError, match='dropout'):
        stgcn_config({'dropout': 1.0})
    assert stgcn_config() == DEFAULT_CONFIG


def test_a_few_training_steps_lower_the_loss(windows):
    trainer = Trainer(CLASSES, TrainOptions(arch='stgcn', lr=1e-3, dropout=0.0))
    x = torch.from_numpy(np.random.default_rng(0).standard_normal(
        (16, 250, 9)).astype(np.float32))
    y = torch.from_numpy(np.arange(16) % 3)
    trainer.network.train()  # batch statistics: eval mode would lag behind in 6 steps
    losses = []
    for _ in range(6):
        loss = trainer._loss(trainer.network(x, None), y)
        trainer.optimiser.zero_grad()
        loss.backward()
        trainer.optimiser.step()
        losses.append(loss.item())
    assert losses[-1] < 0.8 * losses[0], losses


def test_unknown_arch_is_refused():
    with pytest.raises(ValueError, match="arch must be 'gn' or 'stgcn'"):
        Trainer(CLASSES, TrainOptions(arch='resnet'))


def test_model_file_round_trips_with_its_arch(trained):
    result, path = trained
    assert json.loads(config_path(path).read_text())['arch'] == 'stgcn'
    model = load_model(path)
    assert model.arch == 'stgcn' and model.config == result.model.config
    assert set(model.weights) == set(result.model.weights)
    assert any(k.endswith('running_var') for k in model.weights)  # BatchNorm statistics kept
    assert all(np.array_equal(model.weights[k], result.model.weights[k]) for k in model.weights)
    classifier = VisionClassifier(model, 'torch')
    np.testing.assert_allclose(classifier.logits(result.test_features),
                               result.trainer.step_outputs(result.test_features)[-1],
                               rtol=1e-5, atol=1e-5)


def test_numpy_backend_refuses_an_stgcn_model(trained):
    with pytest.raises(ValueError, match='stgcn.npz: an ST-GCN model .* torch backend only'):
        VisionClassifier.load(trained[1], 'numpy')


def _copy(path, tmp_path, edit_header=None, edit_weights=None):
    header = json.loads(config_path(path).read_text())
    weights = dict(np.load(path, allow_pickle=False))
    if edit_weights:
        edit_weights(weights)
    out = tmp_path / 'edited.npz'
    np.savez(out, **weights)
    header['weights']['sha256'] = hashlib.sha256(out.read_bytes()).hexdigest()
    if edit_header:
        edit_header(header)
    config_path(out).write_text(json.dumps(header))
    return out


def test_corrupt_or_mismatched_stgcn_files_are_refused(trained, tmp_path):
    path = trained[1]
    corrupt = tmp_path / 'corrupt.npz'
    corrupt.write_bytes(path.read_bytes()[:-10] + b'0123456789')
    config_path(corrupt).write_text(config_path(path).read_text())
    with pytest.raises(ValueError, match='does not match the sha256'):
        load_model(corrupt)
    with pytest.raises(ValueError, match='configuration .* encoder'):
        load_model(_copy(path, tmp_path, lambda h: h.update(arch='gn')))
    with pytest.raises(ValueError, match="arch is 'resnet'"):
        load_model(_copy(path, tmp_path, lambda h: h.update(arch='resnet')))
    with pytest.raises(ValueError, match="weights do not fit configuration 'stgcn'"):
        load_model(_copy(path, tmp_path, lambda h: h['configuration'].update(
            channels=[64] * 10, strides=[1] * 10)))
    with pytest.raises(ValueError, match='fc.weight has shape .* the configuration needs'):
        load_model(_copy(path, tmp_path, lambda h: h.update(classes=CLASSES + ['mix'])))
    with pytest.raises(ValueError, match='fc.bias is not finite'):
        load_model(_copy(path, tmp_path, edit_weights=lambda w: w['stgcn.fc.bias'].fill(np.nan)))
