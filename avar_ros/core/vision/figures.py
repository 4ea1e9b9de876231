"""Pictures of a training run (PNG): curves, confusion matrix, t-SNE of each step's output."""
from pathlib import Path
from typing import Dict, List, Sequence

import numpy as np


def _pyplot():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def plot_curves(history: Dict[str, list], path, title: str = '') -> None:
    """Loss and accuracy per epoch, training and validation."""
    plt = _pyplot()
    fig, (loss, accuracy) = plt.subplots(1, 2, figsize=(10, 3.8))
    epochs = np.arange(1, len(history['train_loss']) + 1)
    for axis, key in ((loss, 'loss'), (accuracy, 'accuracy')):
        axis.plot(epochs, history[f'train_{key}'], label='train')
        axis.plot(epochs, history[f'val_{key}'], label='validation')
        axis.set_xlabel('epoch')
        axis.set_ylabel(key)
        axis.grid(alpha=0.3)
        axis.legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_confusion(confusion, classes: Sequence[str], path, title: str = '') -> None:
    """Confusion matrix, rows true class, columns predicted, with counts."""
    plt = _pyplot()
    confusion = np.asarray(confusion)
    fig, axis = plt.subplots(figsize=(5.5, 4.8))
    axis.imshow(confusion, cmap='Blues')
    axis.set_xticks(range(len(classes)), classes, rotation=45, ha='right')
    axis.set_yticks(range(len(classes)), classes)
    axis.set_xlabel('predicted')
    axis.set_ylabel('true')
    for (i, j), count in np.ndenumerate(confusion):
        axis.text(j, i, str(count), ha='center', va='center',
                  color='white' if count > confusion.max() / 2 else 'black', fontsize=8)
    axis.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_tsne(step_outputs: List[np.ndarray], labels: np.ndarray, classes: Sequence[str], path,
              seed: int = 0, title: str = '') -> None:
    """t-SNE (sklearn) of the decoder output after each message-passing step, one panel each."""
    from sklearn.manifold import TSNE
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(step_outputs), figsize=(4.2 * len(step_outputs), 4),
                             squeeze=False)
    perplexity = float(min(30, max(2, len(labels) // 4)))
    for step, (axis, outputs) in enumerate(zip(axes[0], step_outputs)):
        points = TSNE(2, perplexity=perplexity, random_state=seed, init='pca').fit_transform(
            np.asarray(outputs, np.float64))
        for k, name in enumerate(classes):
            mine = labels == k
            axis.scatter(points[mine, 0], points[mine, 1], s=9, label=name)
        axis.set_title(f'decoder output after step {step + 1}', fontsize=9)
        axis.set_xticks([])
        axis.set_yticks([])
    axes[0][-1].legend(fontsize=7, loc='best')
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_figures(result, classes: Sequence[str], out_dir, title: str) -> List[Path]:
    """Write curves.png, confusion.png and tsne.png of a `train.TrainResult`; return the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / 'curves.png', out_dir / 'confusion.png', out_dir / 'tsne.png']
    plot_curves(result.trainer.history, paths[0], title)
    plot_confusion(result.test_metrics['confusion'], classes, paths[1],
                   f'{title}\n{result.held_out} split, '
                   f'accuracy {result.test_metrics["accuracy"]:.1%}')
    plot_tsne(result.trainer.step_outputs(result.test_features), result.test_labels, classes,
              paths[2], result.trainer.options.seed, f'{title} ({result.held_out} split)')
    return paths
