"""Loading word vectors: the real model, and clear errors for a missing or broken file."""
import numpy as np
import pytest

from avar_ros.core.audio.vectors import FastTextVectors


def test_model_missing_error_names_the_path_and_how_to_build(tmp_path):
    path = tmp_path / 'absent.bin'
    with pytest.raises(FileNotFoundError, match='absent.bin') as info:
        FastTextVectors(path)
    assert 'scripts/setup.sh' in str(info.value)


@pytest.mark.parametrize('content', [b'', b'not a fasttext model at all'], ids=['empty', 'text'])
def test_file_that_is_no_fasttext_model_is_refused(tmp_path, content):
    path = tmp_path / 'broken.bin'
    path.write_bytes(content)
    with pytest.raises(ValueError, match='broken.bin'):
        FastTextVectors(path)


def test_vectors_are_unit_length_and_related_words_are_closer(vectors):
    sweep, brush, onion = (vectors.vector(w) for w in ('sweep', 'broom', 'onion'))
    assert np.linalg.norm(sweep) == pytest.approx(1.0)
    assert sweep @ brush > sweep @ onion


def test_unseen_words_still_get_a_vector_from_subwords(vectors):
    v = vectors.vector('resweepingly')
    assert np.linalg.norm(v) == pytest.approx(1.0)
    assert v @ vectors.vector('sweeping') > 0.3
