"""`avar transcribe FILE.wav` on a stereo 44.1 kHz file of two espeak-ng lines."""
import re

import numpy as np

from avar_ros.cli.main import main
from avar_ros.core.speech.audio import write_wav
from avar_ros.core.speech.replay import synthesise_track


class Line:
    """An utterance for synthesise_track."""

    def __init__(self, start, text):
        self.start, self.text = start, text


def test_transcribe_prints_each_utterance_with_its_times(tmp_path, capsys):
    track, spans = synthesise_track([Line(0.4, 'I am going to stir the soup'),
                                     Line(3.5, 'please wipe the table')], 6.0, 44100, snr_db=20)
    path = write_wav(tmp_path / 'two_lines.wav', np.repeat(track, 2), 44100, channels=2)
    assert main(['transcribe', str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith('two_lines.wav: 6.00 s at 44100 Hz, 2 channel(s), 2 utterance(s)')
    rows = [re.match(r'\s*([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+(.*)', line).groups()
            for line in lines[1:]]
    assert len(rows) == 2
    assert 'stir' in rows[0][3].lower() and 'wipe' in rows[1][3].lower()
    for (start, end, confidence, _), (true_start, true_end) in zip(rows, spans):
        assert abs(float(start) - true_start) < 0.08 and abs(float(end) - true_end) < 0.1
        assert 0 < float(confidence) <= 1


def test_transcribe_refuses_a_file_that_is_no_wav(tmp_path, capsys):
    path = tmp_path / 'notes.wav'
    path.write_text('these are not samples')
    assert main(['transcribe', str(path)]) == 2
    assert 'not a PCM WAV file' in capsys.readouterr().err
