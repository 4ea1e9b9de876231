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


WORDS = ['sweep', 'julienne', 'resweepingly', 'crème', 'brûlée', 'ß', '日本語', 'a', 'x',
         'Sweep', '</s>', 'spatula-ish']


def test_compact_vectors_equal_fasttexts_own_within_8_bits(vectors):
    import fasttext
    fasttext.FastText.eprint = lambda *args, **kwargs: None
    model = fasttext.load_model(str(vectors.path))
    for word in WORDS:
        assert vectors.subword_ids(word) == list(model.get_subwords(word)[1]), word
        expected = model.get_word_vector(word)
        assert vectors.vector(word) @ (expected / np.linalg.norm(expected)) > 0.9999, word
    assert not vectors.vector('').any() and not model.get_word_vector('').any()


def test_the_compact_matrix_is_8_bit_and_memory_mapped(vectors):
    assert vectors._matrix.dtype == np.int8 and isinstance(vectors._matrix, np.memmap)
    assert vectors._matrix.shape == (len(vectors._ids) + 200000, vectors.dim)


def test_a_changed_model_file_gets_a_new_compact_copy(vectors, tmp_path):
    import os
    copy = tmp_path / 'model.bin'
    copy.write_bytes(vectors.path.read_bytes())
    os.environ['AVAR_CACHE'], old = str(tmp_path / 'cache'), os.environ.get('AVAR_CACHE')
    try:
        first = FastTextVectors(copy)
        assert first.compact.parent == tmp_path / 'cache' / 'fasttext' / 'compact'
        os.utime(copy, ns=(0, 0))
        second = FastTextVectors(copy)
    finally:
        os.environ.pop('AVAR_CACHE') if old is None else os.environ.update(AVAR_CACHE=old)
    assert second.compact != first.compact and (second.compact / 'matrix.npy').is_file()
    np.testing.assert_array_equal(first.vector('sweep'), second.vector('sweep'))
