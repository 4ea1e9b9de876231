"""Fusion model: the fusion formula, validation of inputs, and the pickle-free model file."""
import json

import numpy as np
import pytest

from avar_ros.core.activities import UNKNOWN
from avar_ros.core.fusion.model import config_path, FusionModel, probability_problem, \
    read_audio_temperature, softmax

LABELS = ('sweep', 'wipe', 'cut')


def test_fuse_is_softmax_of_weighted_sum():
    model = FusionModel(LABELS, [2.0, 0.5, 1.0], [1.0, 3.0, 0.5])
    p_v, p_a = np.array([0.2, 0.5, 0.3]), np.array([0.6, 0.1, 0.3])
    expected = softmax(np.array([2.0, 0.5, 1.0]) * p_a + np.array([1.0, 3.0, 0.5]) * p_v)
    np.testing.assert_allclose(model.fuse(p_v, p_a), expected)
    assert model.fuse(p_v, p_a).sum() == pytest.approx(1.0)


def test_no_speech_equals_zero_audio():
    model = FusionModel(LABELS, [5.0, 5.0, 5.0], [2.0, 1.0, 3.0])
    p_v = np.array([0.1, 0.7, 0.2])
    np.testing.assert_allclose(model.fuse(p_v), model.fuse(p_v, np.zeros(3)))


def test_fuse_handles_batches():
    model = FusionModel.unit(LABELS)
    p = softmax(np.random.default_rng(0).normal(size=(4, 3)))
    assert model.fuse(p, p).shape == (4, 3)
    np.testing.assert_allclose(model.fuse(p, p)[2], model.fuse(p[2], p[2]))


def test_strong_speech_overrides_unsure_vision():
    model = FusionModel(LABELS, [6.0] * 3, [3.0] * 3)
    prediction = model.predict([0.4, 0.35, 0.25], [0.02, 0.02, 0.96])
    assert prediction.label == 'cut'


def test_predict_rejects_below_threshold():
    model = FusionModel.unit(LABELS)
    assert model.predict([0.34, 0.33, 0.33], reject_below=0.5).label == UNKNOWN
    assert model.predict([0.34, 0.33, 0.33]).label == 'sweep'


@pytest.mark.parametrize('probabilities, reason', [
    ([0.5, 0.5], '2 probabilities for 3 labels'),
    ([0.5, float('nan'), 0.5], 'NaN'),
    ([1.2, -0.2, 0.0], 'negative'),
    ([0.5, 0.2, 0.2], 'sum to 0.9000'),
], ids=['length', 'nan', 'negative', 'sum'])
def test_probability_problem_names_the_defect(probabilities, reason):
    assert reason in probability_problem(LABELS, probabilities)


def test_probability_problem_accepts_float32_distribution():
    p = np.array([0.1, 0.2, 0.7], dtype=np.float32)
    assert probability_problem(LABELS, p.tolist()) is None


def test_model_file_round_trip(tmp_path):
    model = FusionModel(LABELS, [1.5, 2.0, 0.5], [3.0, 1.0, 2.0], audio_temperature=0.07,
                        info={'trained': True})
    loaded = FusionModel.load(model.save(tmp_path / 'fusion.npz'), LABELS, LABELS)
    assert loaded.labels == LABELS
    np.testing.assert_array_equal(loaded.w_audio, model.w_audio)
    np.testing.assert_array_equal(loaded.w_vision, model.w_vision)
    assert loaded.audio_temperature == 0.07 and loaded.info == {'trained': True}


def test_model_file_is_plain_arrays_and_readable_json(tmp_path):
    path = FusionModel(LABELS, [1.0, 2.0, 3.0], np.ones(3)).save(tmp_path / 'fusion.npz')
    with np.load(path, allow_pickle=False) as data:
        assert sorted(data.files) == ['w_audio', 'w_vision']
    header = json.loads(config_path(path).read_text())
    assert header['classes'] == list(LABELS) and header['version'] == 1
    assert header['weights']['w_audio'] == [1.0, 2.0, 3.0]


def test_load_refuses_weights_of_another_model(tmp_path):
    path = FusionModel.unit(LABELS).save(tmp_path / 'fusion.npz')
    FusionModel(LABELS, np.full(3, 2.0), np.ones(3)).save(tmp_path / 'other.npz')
    (tmp_path / 'other.npz').replace(path)
    with pytest.raises(ValueError, match='does not match the sha256'):
        FusionModel.load(path)


@pytest.mark.parametrize('vision, audio, source', [
    (('sweep', 'cut', 'wipe'), LABELS, 'vision model'),
    (LABELS, ('sweep', 'wipe', 'cut', 'stir'), 'audio model'),
], ids=['vision-order', 'audio-extra-class'])
def test_load_refuses_class_list_mismatch(tmp_path, vision, audio, source):
    path = FusionModel.unit(LABELS).save(tmp_path / 'fusion.npz')
    with pytest.raises(ValueError, match=f'class list of the {source}'):
        FusionModel.load(path, vision, audio)


def test_load_refuses_other_files(tmp_path):
    path = tmp_path / 'other.npz'
    np.savez(path, weights=np.ones(3))
    config_path(path).write_text(json.dumps({'format': 'avar_vision_model', 'version': 1}))
    with pytest.raises(ValueError, match='expected format avar_fusion'):
        FusionModel.load(path)
    config_path(path).unlink()
    with pytest.raises(FileNotFoundError, match='other.json not found'):
        FusionModel.load(path)


def test_constructor_refuses_wrong_weight_shape():
    with pytest.raises(ValueError, match='w_vision must hold 3 finite weights'):
        FusionModel(LABELS, np.ones(3), np.ones(4))


def test_the_audio_temperature_is_read_from_the_model_file_only(tmp_path):
    path = FusionModel(LABELS, np.ones(3), np.ones(3), audio_temperature=0.0123).save(
        tmp_path / 'fusion.npz')
    assert read_audio_temperature(path) == 0.0123
    assert read_audio_temperature(config_path(path)) == 0.0123
    with pytest.raises(FileNotFoundError):
        read_audio_temperature(tmp_path / 'missing.npz')


def test_no_config_copies_the_audio_temperature():
    import yaml
    from avar_ros.core.share import share_path
    config = yaml.safe_load(share_path('config', 'audio_classifier.yaml').read_text())
    assert 'temperature' not in config['/**/audio_classifier']['ros__parameters']
    installed = share_path('models', 'fusion_default.npz')
    assert read_audio_temperature(installed) == FusionModel.load(installed).audio_temperature
