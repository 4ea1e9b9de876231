"""The fusion figure is written as a PNG from evaluation results."""
import numpy as np

from avar_ros.core.fusion.figures import confusion_figure
from avar_ros.core.fusion.training import evaluate

LABELS = ('sweep', 'wipe', 'cut')


def test_confusion_figure_writes_png(tmp_path):
    y = np.array([0, 1, 2, 2])
    results = {'vision alone': evaluate(y, np.eye(3)[[0, 1, 1, 2]], LABELS),
               'fused': evaluate(y, np.eye(3)[y], LABELS)}
    path = confusion_figure(results, LABELS, tmp_path / 'f' / 'fusion.png', 'synthetic toy',
                            {'silent': {'vision': 0.5, 'fused': 0.5}})
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and path.stat().st_size > 5000
