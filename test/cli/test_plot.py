"""`avar plot` and the activity log: the session picture of a recording and a run's answers."""
import numpy as np
import pytest

from avar_ros.cli.main import main
from avar_ros.cli.plot import read_log, session_figure, write_log
from avar_ros.core.data.synthetic import generate_session
from avar_ros.core.stamps import NS_PER_S, seconds_to_ns
from avar_ros.core.visualization.timeline import truth_spans

ORIGIN = 1_780_000_000 * NS_PER_S + 123_456_789  # ns: the replayed stamp of the first frame
PNG = b'\x89PNG\r\n\x1a\n'


@pytest.fixture(scope='module')
def session():
    """A SYNTHETIC session of two activities, one line spoken in each."""
    return generate_session(4, segments=2, segment_duration=(4.0, 4.0), transition=(0.5, 0.5),
                            speech_rate=1.0, neutral_rate=0.0, contradiction_rate=0.0)


def entries_for(session, rate=2.0, fused_offset_ns=0):
    """A log as `avar demo` writes it: one answer per 2 s, the first utterance fused."""
    t0 = session.stamps[0]
    first = session.utterances[0]
    end = ORIGIN + seconds_to_ns(max(first.end - t0, 0.0) / rate) + fused_offset_ns
    log = [{'kind': 'session', 'recording': 'x.npz', 'origin_ns': ORIGIN, 'rate': rate}]
    for k in range(1, 4):
        log.append({'kind': 'activity', 'stamp_ns': ORIGIN + k * NS_PER_S,
                    'window_start_ns': ORIGIN + (k - 1) * NS_PER_S, 'label': 'cut',
                    'confidence': 0.7, 'vision_label': 'unknown' if k == 2 else 'cut',
                    'vision_confidence': 0.4, 'used_audio': k == 3,
                    'audio_stamp_ns': end if k == 3 else None})
    log.append({'kind': 'audio', 'stamp_ns': end, 'start_ns': end - NS_PER_S, 'label': 'cut',
                'confidence': 0.9})
    return log


def test_truth_spans_are_the_runs_of_equal_labels_without_the_gaps():
    times = np.arange(7.0)
    assert truth_spans(times, ['', 'cut', 'cut', '', 'stir', 'stir', 'stir']) == [
        (1.0, 2.0, 'cut'), (4.0, 6.0, 'stir')]


def test_figure_marks_exactly_the_fused_utterance(session, tmp_path):
    assert len(session.utterances) == 2
    counts = session_figure(session, entries_for(session), tmp_path / 's.png', 'SYNTHETIC')
    assert counts == {'answers': 3, 'utterances': 2, 'fused_utterances': 1}
    assert (tmp_path / 's.png').read_bytes()[:8] == PNG
    # one nanosecond off is another stamp: not that utterance
    off = session_figure(session, entries_for(session, fused_offset_ns=1), tmp_path / 'o.png', '')
    assert off['fused_utterances'] == 0


def test_plot_command_reads_the_log_and_refuses_a_broken_one(session, tmp_path, capsys):
    session.save(tmp_path / 'session.npz')
    write_log(tmp_path / 'run.jsonl', entries_for(session))
    assert read_log(tmp_path / 'run.jsonl') == entries_for(session)
    out = tmp_path / 'timeline.png'
    assert main(['plot', str(tmp_path / 'session.npz'), '--activities',
                 str(tmp_path / 'run.jsonl'), '-o', str(out)]) == 0
    assert f'{out}: 3 answers, 2 utterances (1 fused)' in capsys.readouterr().out
    assert out.read_bytes()[:8] == PNG
    assert main(['plot', str(tmp_path / 'session.npz'), '-o', str(tmp_path / 'bare.png')]) == 0
    assert '0 answers, 2 utterances (0 fused)' in capsys.readouterr().out
    (tmp_path / 'broken.jsonl').write_text('{"kind": "activity"}\n')
    assert main(['plot', str(tmp_path / 'session.npz'), '--activities',
                 str(tmp_path / 'broken.jsonl'), '-o', str(out)]) == 2
    assert 'starts with a session line' in capsys.readouterr().err
