"""The open-world commands end to end on SYNTHETIC data.

`avar train openset`, `avar enroll`, `avar evaluate vision --unknown`, `avar evaluate enroll`.
"""
import json
import re
from pathlib import Path

import pytest

from avar_ros.cli.main import main
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.synthetic import generate_clips
from avar_ros.core.vision.enrollment import OpenWorldClassifier
from avar_ros.core.vision.openset import SCORES

DEFAULT = Path(__file__).resolve().parents[2] / 'models' / 'vision_default.npz'


@pytest.fixture(scope='module')
def fitted(tmp_path_factory):
    """The default model with an open-set head fitted by the command on few SYNTHETIC clips."""
    path = tmp_path_factory.mktemp('openset') / 'vision.npz'
    assert main(['train', 'openset', '--model', str(DEFAULT), '--clips-per-class', '3',
                 '--out', str(path)]) == 0
    return path


def test_train_openset_stores_score_threshold_and_its_data(fitted, capsys):
    header = json.loads(fitted.with_suffix('.json').read_text())['open_set']
    assert header['score'] in SCORES
    assert header['fit']['tpr'] == 0.985 and 'SYNTHETIC' in header['fit']['known']
    assert len(header['prototypes']) == len(header['base_classes']) == 7


def test_enroll_adds_the_class_with_verb_and_provenance(fitted, tmp_path, capsys):
    clips = tmp_path / 'wave'
    write_dataset(clips, generate_clips(['wave'], 3, 5))
    out = tmp_path / 'vision_wave.npz'
    assert main(['enroll', '--model', str(fitted), '--label', 'wave', '--verb', 'wave',
                 '--synonyms', 'greet, hail', '--clips', str(clips), '--out', str(out)]) == 0
    assert "'wave' (verb 'wave')" in capsys.readouterr().out
    enrolled = json.loads(out.with_suffix('.json').read_text())['open_set']['enrolled']
    assert [(e['label'], e['verb'], e['synonyms']) for e in enrolled] == [
        ('wave', 'wave', ['greet', 'hail'])]
    assert len(enrolled[0]['provenance']) == 3 and 'windows)' in enrolled[0]['provenance'][0]
    assert OpenWorldClassifier.load(out).labels[-1] == 'wave'
    assert main(['enroll', '--model', str(out), '--label', 'wave', '--verb', 'wave',
                 '--clips', str(clips), '--out', str(tmp_path / 'again.npz')]) == 2
    assert "label 'wave' already exists" in capsys.readouterr().err


def test_evaluate_vision_reports_the_open_set_figures(fitted, tmp_path, capsys):
    known, unknown = tmp_path / 'known', tmp_path / 'unknown'
    write_dataset(known, generate_clips(['sweep', 'wipe', 'cut', 'stir', 'roll', 'mix', 'peel'],
                                        2, 6))
    write_dataset(unknown, generate_clips(['walk_past', 'drink'], 2, 7))
    assert main(['evaluate', 'vision', '--model', str(fitted), '--data', str(known),
                 '--split', 'all', '--unknown', str(unknown)]) == 0
    printed = capsys.readouterr().out
    assert re.search(r'AUROC \d\.\d{3}, FPR at 95 % TPR \d\.\d{3}', printed), printed
    assert re.search(r'unknown windows rejected [\d.]+% \(drink \d+%, walk_past \d+%\)', printed)
    assert re.search(r'known accuracy rejection off [\d.]+%, on [\d.]+%', printed)


def test_evaluate_enroll_prints_the_summary_line(capsys, tmp_path):
    assert main(['evaluate', 'enroll', '--shots', '1,5', '--classes', 'roll', '--train-clips',
                 '3', '--epochs', '1', '--cache', str(tmp_path)]) == 0
    assert len(list(tmp_path.glob('*.npz'))) == 1  # the model without roll, kept for a rerun
    lines = capsys.readouterr().out.strip().splitlines()
    assert 'SYNTHETIC' in lines[0] and lines[1].strip().startswith('roll:')
    assert re.fullmatch(r'enroll: shots=5 new_class_recall=[01]\.\d\d '
                        r'old_class_accuracy_drop=-?[01]\.\d\d', lines[-1]), lines[-1]
