"""The picture of a session (PNG): truth, vision and fused answers, utterances, on one time axis.

Times are seconds on the recording's clock (0 = its first frame). Colours are those of the RViz
markers (`markers.activity_colour`), so a class looks the same in both.
"""
from dataclasses import dataclass
from typing import List, Optional, Sequence

import numpy as np

from avar_ros.core.activities import UNKNOWN
from avar_ros.core.data.sequence import NO_LABEL
from avar_ros.core.visualization.markers import activity_colour, NO_ACTIVITY_COLOUR

LANES = ('ground truth', 'vision', 'fused', 'speech')


@dataclass(frozen=True)
class Answer:
    """One /avar/activity: its window [start, end] (s), fused and vision answers."""

    start: float
    end: float
    label: str
    confidence: float
    vision_label: str
    vision_confidence: float
    used_audio: bool


@dataclass(frozen=True)
class SpokenLine:
    """One utterance [start, end] (s), its text, the audio answer, and whether it was fused.

    `label` is the audio classifier's answer, 'unknown' when it rejected the line, None when it
    gave none (no verb) or it is not known.
    """

    start: float
    end: float
    text: str
    label: Optional[str]
    fused: bool


def truth_spans(times: np.ndarray, labels: Sequence[str]) -> List[tuple]:
    """Return (start, end, label) runs of equal per-frame ground truth, NO_LABEL runs left out."""
    spans, begin = [], 0
    for i in range(1, len(labels) + 1):
        if i == len(labels) or labels[i] != labels[begin]:
            if labels[begin] != NO_LABEL:
                spans.append((float(times[begin]), float(times[i - 1]), str(labels[begin])))
            begin = i
    return spans


def draw_timeline(path, times: np.ndarray, truth: Optional[Sequence[str]], classes: Sequence[str],
                  answers: Sequence[Answer] = (), lines: Sequence[SpokenLine] = (),
                  title: str = '') -> None:
    """Write the session picture to `path`.

    Args:
        path: the PNG to write.
        times: (F,) frame times in seconds (for the ground truth and the axis range).
        truth: F per-frame labels (NO_LABEL between activities), or None when unknown.
        classes: the class list, whose order gives the colours.
        answers: the pipeline's answers; none for a recording alone.
        lines: the utterances of the session.
        title: figure title.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    fig, (lanes, confidence) = plt.subplots(
        2, 1, figsize=(14, 5.6), sharex=True, gridspec_kw={'height_ratios': [2.2, 1]})
    row = {name: len(LANES) - 1 - i for i, name in enumerate(LANES)}

    def bar(lane, start, end, label, alpha=1.0, hatch=None, edge=None):
        unknown = label == UNKNOWN
        lanes.broken_barh([(start, max(end - start, 0.05))], (row[lane] - 0.35, 0.7),
                          facecolors=activity_colour(label, classes), alpha=alpha,
                          hatch='///' if unknown else hatch, edgecolor=edge or 'white',
                          linewidth=0.8)

    for start, end, label in truth_spans(times, truth) if truth is not None else ():
        bar('ground truth', start, end, label)
    # Windows overlap when hop < window: draw each from the previous end to its own end
    previous = None
    for a in sorted(answers, key=lambda a: a.end):
        start = a.start if previous is None else max(a.start, previous)
        bar('vision', start, a.end, a.vision_label, alpha=0.35 + 0.65 * a.vision_confidence)
        bar('fused', start, a.end, a.label, alpha=0.35 + 0.65 * a.confidence,
            edge='black' if a.used_audio else None)
        previous = a.end
    last = float(times[-1]) if len(times) else 0.0
    for i, line in enumerate(lines):
        bar('speech', line.start, line.end, line.label, edge='black' if line.fused else None)
        near_end = line.start > last - 0.15 * max(last, 1.0)  # keep the text inside the axes
        # two rows of text, alternating, so that neighbouring lines do not overprint
        lanes.text(line.end if near_end else line.start, row['speech'] - 0.42 - 0.28 * (i % 2),
                   _short(line.text), fontsize=7, va='top', ha='right' if near_end else 'left',
                   color='black' if line.fused else 'dimgrey',
                   fontweight='bold' if line.fused else 'normal')
    lanes.set_yticks([row[n] for n in LANES], LANES)
    lanes.set_ylim(-1.15, len(LANES) - 0.5)
    lanes.grid(axis='x', alpha=0.3)
    handles = [Patch(facecolor=activity_colour(c, classes), label=c) for c in classes]
    handles += [Patch(facecolor=NO_ACTIVITY_COLOUR, hatch='///', label='unknown'),
                Patch(facecolor=NO_ACTIVITY_COLOUR, label='no answer'),
                Patch(facecolor='white', edgecolor='black', label='fused with speech (bold)')]
    lanes.legend(handles=handles, ncol=len(handles), fontsize=7, loc='upper center',
                 bbox_to_anchor=(0.5, 1.13), frameon=False)

    ends = [a.end for a in sorted(answers, key=lambda a: a.end)]
    for key, style, name in (('vision_confidence', '--', 'vision'), ('confidence', '-', 'fused')):
        values = [getattr(a, key) for a in sorted(answers, key=lambda a: a.end)]
        confidence.plot(ends, values, style, marker='o', markersize=3, label=name)
    for a in answers:
        if a.label == UNKNOWN or a.vision_label == UNKNOWN:
            confidence.plot(a.end, a.confidence, 'x', color='black')
    confidence.set_ylim(0, 1.05)
    confidence.set_ylabel('confidence')
    confidence.set_xlabel('time (s) from the first frame of the recording')
    confidence.grid(alpha=0.3)
    if answers:
        confidence.legend(fontsize=8, loc='lower right')
    lanes.set_xlim(float(times[0]) if len(times) else 0.0, float(times[-1]) + 0.5
                   if len(times) else 1.0)
    fig.suptitle(title, fontsize=10, y=0.995)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _short(text: str, limit: int = 34) -> str:
    return text if len(text) <= limit else text[:limit - 3] + '...'
