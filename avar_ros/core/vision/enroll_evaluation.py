"""Leave-one-class-out evaluation of enrolment on SYNTHETIC data (`avar evaluate enroll`).

For each class k: train a vision model without k (a small budget, see `EnrolBudget`), fit its
open-set head on validation clips of the other classes, enrol k from `shots` clips of it, and
measure on clips of fresh performers: recall of k, accuracy on the old classes before and after
(closed-set argmax, rejection off, so that only the enrolment is measured), enrolment seconds.

The models trained without k can be cached (`cached_trainer`): a rerun with the same budget
loads them instead of training (the seeds fix the clips, so the same budget means the same data).
"""
import hashlib
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional, Sequence

import numpy as np

from avar_ros.core.data.synthetic import generate_clips
from avar_ros.core.vision.classifier import VisionClassifier
from avar_ros.core.vision.enrollment import (calibrate, enrolment_windows, labelled_windows,
                                             refined_frames)


@dataclass
class EnrolBudget:
    """Data and training budget of one leave-one-class-out run (smaller than `avar train`)."""

    train_clips: int = 20       # per class, to train the model without k
    calibration_clips: int = 40  # per old class, as `avar train openset`
    test_clips: int = 12        # per class, fresh performers
    enrol_clips: int = 5        # clips of k available as shots
    epochs: int = 6
    conf: str = 'conf1'         # the fastest configuration to train
    seed: int = 0


def train_without(sequences, classes: Sequence[str], budget: EnrolBudget) -> VisionClassifier:
    """Train a vision model on `sequences` (their labels among `classes`) with the budget."""
    from avar_ros.core.vision.train import (clip_windows, derive_timing, speed_variants, train,
                                            TrainOptions)
    options = derive_timing(sequences, TrainOptions(conf=budget.conf, epochs=budget.epochs,
                                                    patience=5, seed=budget.seed))
    data = clip_windows(sequences, list(classes), options, speed_variants(options))
    return VisionClassifier(train(data, list(classes), options, progress=False).model)


def cached_trainer(directory, trainer: Callable = train_without) -> Callable:
    """Return a trainer that loads the model of the same classes and budget from `directory`.

    A new one is trained with `trainer` and saved there, named by a hash of the classes and the
    training part of the budget (clips, epochs, configuration, seed) and of the training code
    (train.py, so that a change there trains them anew).
    """
    from avar_ros.core.vision import train as train_module
    from avar_ros.core.vision.model_file import save_model

    def cached(sequences, classes: Sequence[str], budget: EnrolBudget) -> VisionClassifier:
        key = json.dumps({'classes': list(classes), 'train_clips': budget.train_clips,
                          'epochs': budget.epochs, 'conf': budget.conf, 'seed': budget.seed,
                          'code': hashlib.sha256(Path(train_module.__file__).read_bytes())
                          .hexdigest()})
        path = Path(directory) / f'{hashlib.sha256(key.encode()).hexdigest()[:16]}.npz'
        if path.is_file():
            return VisionClassifier.load(path)
        classifier = trainer(sequences, classes, budget)
        save_model(path, classifier.model)
        return classifier
    return cached


def evaluate_class(held_out: str, classes: Sequence[str], clips: Dict[str, Dict[str, list]],
                   shots: Sequence[int], budget: EnrolBudget,
                   trainer: Callable = train_without, refine: Callable = refined_frames) -> dict:
    """Run the leave-one-class-out protocol for class `held_out`; return its figures.

    `refine`: see `labelled_windows` (the evaluation refines each clip once).
    """
    old = [c for c in classes if c != held_out]
    start = time.perf_counter()
    classifier = trainer([s for c in old for s in clips[c]['train']], old, budget)
    train_seconds = time.perf_counter() - start
    fitted = calibrate(classifier, [s for c in old for s in clips[c]['calibration']],
                       refine=refine)
    model = fitted.model
    test = [s for c in classes for s in clips[c]['test']]
    windows, labels, _ = labelled_windows(model, test, model.hop, refine)
    is_new = labels == held_out
    before = np.asarray(fitted.labels)[fitted.outputs(windows)[0].argmax(1)]
    out = {'class': held_out, 'train_seconds': round(train_seconds, 1),
           'old_accuracy_before': float(np.mean(before[~is_new] == labels[~is_new])),
           'test_windows': {'old': int((~is_new).sum()), 'new': int(is_new.sum())}, 'shots': {}}
    for n in shots:
        start = time.perf_counter()
        examples = [w for s in clips[held_out]['enrol'][:n]
                    for w in enrolment_windows(*refine(s), model.window_duration)]
        enrolled = fitted.enrolled(held_out, held_out, examples, [f'{n} SYNTHETIC clips'])
        seconds = time.perf_counter() - start
        after = np.asarray(enrolled.labels)[enrolled.outputs(windows)[0].argmax(1)]
        out['shots'][n] = {
            'new_class_recall': float(np.mean(after[is_new] == held_out)),
            'old_accuracy_after': float(np.mean(after[~is_new] == labels[~is_new])),
            'enrol_seconds': round(seconds, 3), 'example_windows': len(examples)}
    return out


def synthetic_clips(classes: Sequence[str], budget: EnrolBudget) -> Dict[str, Dict[str, list]]:
    """Generate the SYNTHETIC clips of every class and role, each role with its own seed."""
    roles = {'train': budget.train_clips, 'calibration': budget.calibration_clips,
             'test': budget.test_clips, 'enrol': budget.enrol_clips}
    return {c: {role: generate_clips([c], n, 8000 + 100 * budget.seed + 10 * k + r)
                for r, (role, n) in enumerate(roles.items())}
            for k, c in enumerate(classes)}


def evaluate_enrolment(classes: Sequence[str], shots: Sequence[int],
                       budget: Optional[EnrolBudget] = None, only: Sequence[str] = (),
                       report: Callable[[dict], None] = lambda r: None,
                       trainer: Callable = train_without) -> dict:
    """Run every held-out class (or those in `only`); return per-class results and means."""
    budget = budget or EnrolBudget()
    clips = synthetic_clips(classes, budget)
    refined = {}

    def refine(sequence):
        if id(sequence) not in refined:
            refined[id(sequence)] = refined_frames(sequence)
        return refined[id(sequence)]
    results: List[dict] = []
    for held_out in (only or classes):
        results.append(evaluate_class(held_out, classes, clips, shots, budget, trainer, refine))
        report(results[-1])
    mean = {}
    for n in shots:
        rows = [r['shots'][n] for r in results]
        mean[n] = {
            'new_class_recall': float(np.mean([r['new_class_recall'] for r in rows])),
            'old_class_accuracy_drop': float(np.mean([
                r['old_accuracy_before'] - s['old_accuracy_after']
                for r, s in zip(results, rows)])),
            'enrol_seconds': float(np.mean([s['enrol_seconds'] for s in rows]))}
    return {'budget': asdict(budget), 'classes': results, 'mean': mean}
