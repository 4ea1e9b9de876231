"""The fusion figure: confusion matrices of vision, audio and fused answers, accuracy by speech."""
from pathlib import Path
from typing import Dict, Mapping, Sequence

import numpy as np


def confusion_figure(results: Mapping[str, Dict], labels: Sequence[str], path, title: str,
                     by_kind: Mapping[str, Mapping[str, float]] = None) -> Path:
    """Write a PNG with one confusion matrix per entry of `results`, rows over all windows.

    Rows are divided by the class's window count, unanswered windows included (no speech for
    audio alone), so the diagonal is the per-class accuracy.

    Args:
        results: name -> `training.evaluate` output ('confusion', 'support', 'accuracy').
        labels: class names, in matrix order.
        path: PNG to write.
        title: figure title (say what the data is).
        by_kind: optional kind of speech -> {'vision': acc, 'fused': acc}, drawn as bars.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    panels = len(results) + (1 if by_kind else 0)
    fig, axes = plt.subplots(1, panels, figsize=(3.6 * panels, 3.9))
    for ax, (name, result) in zip(axes, results.items()):
        support = np.array([result['support'][label] for label in labels], dtype=float)
        rows = np.asarray(result['confusion'], dtype=float) / np.maximum(support, 1)[:, None]
        ax.imshow(rows, vmin=0, vmax=1, cmap='Blues')
        for (i, j), value in np.ndenumerate(rows):
            if value >= 0.05:
                ax.text(j, i, f'{value:.2f}'[1:] if value < 1 else '1', ha='center',
                        va='center', fontsize=6, color='white' if value > 0.6 else 'black')
        ax.set_xticks(range(len(labels)), labels, rotation=60, fontsize=7)
        ax.set_yticks(range(len(labels)), labels, fontsize=7)
        ax.set_title(f'{name}\naccuracy {result["accuracy"]:.3f}', fontsize=9)
        ax.set_xlabel('answer', fontsize=7)
    axes[0].set_ylabel('truth', fontsize=7)
    if by_kind:
        ax = axes[-1]
        kinds = list(by_kind)
        x = np.arange(len(kinds))
        for offset, source in ((-0.2, 'vision'), (0.2, 'fused')):
            ax.bar(x + offset, [by_kind[k][source] for k in kinds], 0.4, label=source)
        ax.set_xticks(x, kinds, fontsize=7)
        ax.set_ylim(0, 1)
        ax.set_title('accuracy by what was said', fontsize=9)
        ax.legend(fontsize=7, loc='lower left')
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
