"""Corpus extraction and the cache key of the offline fastText model."""
import gzip
import json
from dataclasses import replace

from avar_ros.core.audio import fasttext_model as ft

GCIDE_SAMPLE = """Sweep \\Sweep\\ (sw[=e]p), v. t. [imp. & p. p. {Swept}.]
   To pass a broom across (a surface) so as to remove loose dirt;
   as, to sweep a floor. --Shak.
   [1913 Webster]

Broom \\Broom\\, n.
   A besom or brush with a long handle.
   [1913 Webster]
"""
WORDNET_SAMPLE = (
    '  1 This software and database is being provided to you, the LICENSEE, by\n'
    '01392080 35 v 02 sweep 0 broom 0 001 @ 01389329 v 0000 01 + 08 00 | sweep with a broom or as '
    'if with a broom; "Sweep the crumbs off the table"  \n')


def test_gcide_paragraphs_lose_pronunciation_tags_and_authors(tmp_path):
    path = tmp_path / 'gcide.dict.dz'
    with gzip.open(path, 'wt') as f:
        f.write(GCIDE_SAMPLE)
    lines = list(ft.gcide_lines(path))
    assert len(lines) == 2
    assert lines[0].startswith('sweep v t to pass a broom across a surface')
    assert 'webster' not in lines[0] and 'shak' not in lines[0] and 'sw' not in lines[0].split()
    assert lines[1] == 'broom n a besom or brush with a long handle'


def test_wordnet_synsets_give_their_words_and_gloss(tmp_path):
    path = tmp_path / 'data.verb'
    path.write_text(WORDNET_SAMPLE)
    assert list(ft.wordnet_lines([path])) == [
        'sweep broom sweep with a broom or as if with a broom sweep the crumbs off the table']


def test_cache_key_changes_with_parameters_files_and_nothing_else(tmp_path):
    corpus = tmp_path / 'corpus.txt'
    corpus.write_text('one two three')
    params = ft.TrainingParameters()
    key = ft.build_key([corpus], params)
    assert ft.build_key([corpus], params) == key
    assert ft.build_key([corpus], replace(params, dim=50)) != key
    corpus.write_text('one two four')
    assert ft.build_key([corpus], params) != key


def test_model_is_current_only_with_its_file_and_matching_stamp(tmp_path):
    model = tmp_path / 'm.bin'
    assert not ft.is_current(model, 'k')
    model.write_bytes(b'x')
    ft.sidecar_path(model).write_text(json.dumps({'key': 'k'}))
    assert ft.is_current(model, 'k')
    assert not ft.is_current(model, 'other')
    ft.sidecar_path(model).write_text('{broken')
    assert not ft.is_current(model, 'k')


def test_tokens_are_lowercase_words_with_inner_apostrophes():
    assert ft.tokens("I'm Sweeping, the floor's 2nd corner!") == [
        "i'm", 'sweeping', 'the', "floor's", 'nd', 'corner']
