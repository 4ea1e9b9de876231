"""Model files: round trip, and refusal of corrupt or mismatched files with a clear message."""
import json

import numpy as np
import pytest
from vision_helpers import random_model

from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.model_file import config_path, load_model, save_model


@pytest.fixture
def saved(tmp_path):
    model = random_model('conf3', seed=1)
    path = tmp_path / 'vision_test.npz'
    save_model(path, model)
    return model, path


def test_round_trip_keeps_weights_and_everything_needed_to_use_them(saved):
    model, path = saved
    loaded = load_model(path)
    assert loaded.classes == model.classes and loaded.n_frames == model.n_frames
    assert loaded.window_duration == model.window_duration and loaded.config == model.config
    np.testing.assert_allclose(loaded.feature_std, model.feature_std)
    assert set(loaded.weights) == set(model.weights)
    for name, value in model.weights.items():
        np.testing.assert_array_equal(loaded.weights[name], value)
    assert json.loads(config_path(path).read_text())['info']['seed'] == 1


def test_loaded_model_classifies_like_the_saved_one_on_both_backends(saved):
    model, path = saved
    rng = np.random.default_rng(0)
    stamps = np.linspace(0, 2, 40)
    joints = rng.normal(0, 0.3, (40, 25, 4)).astype(np.float32)
    joints[..., 3] = 0.8
    direct = VisionClassifier(model).probabilities([(stamps, joints)])
    for backend in ('numpy', 'torch'):
        p = VisionClassifier.load(path, backend).probabilities([(stamps, joints)])
        np.testing.assert_allclose(p, direct, atol=1e-5)
    assert direct.sum() == pytest.approx(1.0)


def test_embeddings_are_the_decoder_input_on_both_backends(saved):
    model, path = saved
    rng = np.random.default_rng(2)
    windows = [(np.linspace(0, 2, 30), rng.normal(0, 0.3, (30, 25, 4)).astype(np.float32))
               for _ in range(3)]
    reference = None
    for backend in ('numpy', 'torch'):
        classifier = VisionClassifier.load(path, backend)
        z = classifier.embeddings(windows)
        assert z.shape == (3, model.config['latent']) and z.dtype == np.float32
        logits = classifier.logits_from_embeddings(z)
        np.testing.assert_allclose(np.exp(logits) / np.exp(logits).sum(1, keepdims=True),
                                   classifier.probabilities(windows), atol=1e-5)
        reference = z if reference is None else reference
        np.testing.assert_allclose(z, reference, atol=1e-4)


def edit_json(path, change):
    header = json.loads(config_path(path).read_text())
    change(header)
    config_path(path).write_text(json.dumps(header))


@pytest.mark.parametrize('break_it, message', [
    (lambda p: p.write_bytes(p.read_bytes()[:-50]), 'sha256'),
    (lambda p: config_path(p).unlink(), 'file missing'),
    (lambda p: config_path(p).write_text('{"format": '), 'Expecting value'),
    (lambda p: edit_json(p, lambda h: h.update(version=99)), 'format version 99'),
    (lambda p: edit_json(p, lambda h: h['classes'].pop()), r'needs \(\d+, 6\)'),
    (lambda p: edit_json(p, lambda h: h['configuration'].update(core='nmlp')), 'do not fit'),
    (lambda p: edit_json(p, lambda h: h['configuration'].update(aggregation='max')),
     "aggregation='max'"),
    (lambda p: edit_json(p, lambda h: h['normalisation'].update(std=[0.0] * 9)), 'std'),
    (lambda p: edit_json(p, lambda h: h.update(n_frames=1)), 'n_frames'),
], ids=['truncated', 'no-json', 'bad-json', 'version', 'classes', 'conf', 'aggregation',
        'std', 'n_frames'])
def test_corrupt_or_mismatched_file_is_refused_with_a_clear_message(saved, break_it, message):
    _, path = saved
    break_it(path)
    with pytest.raises(ValueError, match=message) as err:
        load_model(path)
    assert str(path.name) in str(err.value) or 'vision model' in str(err.value)


def test_missing_weights_file_is_refused(tmp_path):
    with pytest.raises(ValueError, match='file missing'):
        load_model(tmp_path / 'nothing.npz')
