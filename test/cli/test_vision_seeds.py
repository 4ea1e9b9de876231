"""`avar train vision-seeds` and `avar evaluate vision-compare` on a tiny SYNTHETIC dataset."""
import json

import numpy as np
import pytest

from avar_ros.cli.main import main
from avar_ros.core.data.dataset import write_dataset
from avar_ros.core.data.synthetic import generate_clip, generate_session

LABELS = ('sweep', 'cut', 'roll')


@pytest.fixture(scope='module')
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp('data')
    write_dataset(root, [generate_clip(label, seed=i * 3 + k, duration=3.0)
                         for i in range(4) for k, label in enumerate(LABELS)])
    return root


@pytest.fixture(scope='module')
def summary(dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp('seeds') / 'summary.json'
    assert main(['train', 'vision-seeds', '--data', str(dataset), '--seeds', '0,1,2',
                 '--epochs', '1', '--epoch-windows', '32', '--split', 'clips',
                 '--fresh', str(dataset),
                 '--out', str(out)]) == 0
    return out


def test_seeds_summary_has_one_run_per_seed_and_intervals(summary):
    data = json.loads(summary.read_text())
    assert [r['seed'] for r in data['runs']] == [0, 1, 2]
    run = data['runs'][0]
    assert run['test']['window']['total'] >= 3 and run['test']['clip']['total'] == 3
    low, high = run['test']['window']['wilson95']
    assert low <= run['test']['window']['accuracy'] <= high
    rows = {(r['model'], r['on']): r for r in data['intervals']['rows']}
    assert set(rows) == {(m, on) for m in ('graph network conf1', 'logistic regression',
                                           'random forest') for on in ('test', 'fresh')}
    accuracies = [r['test']['window']['accuracy'] for r in data['runs']]
    assert rows[('graph network conf1', 'test')]['window']['mean'] == pytest.approx(
        np.mean(accuracies))
    assert rows[('graph network conf1', 'test')]['window']['half_width95'] >= 0
    assert all((summary.parent / f'seed{s}.npz').is_file() for s in (0, 1, 2))


def test_each_seed_trains_its_own_model(summary):
    models = [json.loads((summary.parent / f'seed{s}.json').read_text()) for s in (0, 1, 2)]
    assert [m['info']['options']['seed'] for m in models] == [0, 1, 2]
    assert len(set(m['weights']['sha256'] for m in models)) == 3


def test_compare_prints_every_model_and_baseline(dataset, summary, tmp_path, capsys):
    session = tmp_path / 'session.npz'
    generate_session(3, list(LABELS), segment_duration=(4.0, 5.0), segments=4).save(session)
    out = tmp_path / 'table.md'
    models = ','.join(str(summary.parent / f'seed{s}.npz') for s in (0, 1))
    capsys.readouterr()
    assert main(['evaluate', 'vision-compare', '--models', models, '--data', str(dataset),
                 '--session', str(session), '--timing-windows', '5', '--out', str(out)]) == 0
    printed = capsys.readouterr().out
    assert 'SYNTHETIC' in printed and out.read_text().strip() == printed.strip()
    rows = json.loads(out.with_suffix('.json').read_text())
    assert [r['model'] for r in rows][2:] == ['logistic regression', 'random forest']
    assert all(r['ms_per_window'] > 0 and r[dataset.name]['window']['total'] > 0 for r in rows)
    assert rows[0]['session']['window']['total'] == rows[2]['session']['window']['total'] > 0


def test_combine_merges_seed_runs_into_the_same_intervals(summary, tmp_path, capsys):
    data = json.loads(summary.read_text())
    parts = []
    for k, runs in enumerate((data['runs'][:1], data['runs'][1:])):
        parts.append(tmp_path / f'part{k}.json')
        parts[-1].write_text(json.dumps({**data, 'runs': runs}))
    out = tmp_path / 'combined.json'
    assert main(['train', 'vision-seeds-combine', *map(str, parts), '--out', str(out)]) == 0
    assert json.loads(out.read_text())['intervals'] == data['intervals']
    assert main(['train', 'vision-seeds-combine', str(parts[0]), str(parts[0]),
                 '--out', str(out)]) == 2
    assert 'a seed appears twice' in capsys.readouterr().err
