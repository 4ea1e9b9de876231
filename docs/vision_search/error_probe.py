"""Where a model's errors on a later part lie: confusions, clips, and joints absent from the windows.

For every window of LATER (cut as `avar evaluate vision --split all` cuts them) it compares the
wrong windows with the right ones: the share of each joint undetected for the whole window, the
confusions and the clips the errors fall in. This found the pose2d gap (docs/vision.md, "Limb
dropout"): the wrong windows had lost an elbow and a wrist.

    python docs/vision_search/error_probe.py MODEL.npz LATER
"""
import sys
from collections import Counter
from dataclasses import replace

import numpy as np

from avar_ros.core.data.dataset import load_dataset
from avar_ros.core.skeleton.body25 import BODY_25
from avar_ros.core.vision.model_file import load_model
from avar_ros.core.vision.seeds import model_probabilities
from avar_ros.core.vision.train import clip_windows, TrainOptions


def main(model_path: str, later_dir: str) -> None:
    """Print accuracy, joints absent more often in wrong windows, confusions, clips."""
    model = load_model(model_path)
    known = {k: v for k, v in model.info['options'].items()
             if k in TrainOptions.__dataclass_fields__}
    options = replace(TrainOptions(**known), split='clips')
    later = clip_windows(load_dataset(later_dir), model.classes, options)
    predicted = model_probabilities(model, later).argmax(1)
    right = predicted == later.labels
    print(f'accuracy {right.mean():.1%} of {len(right)} windows')
    absent = later.joints[..., 3].max(1) == 0.0
    for joint, name in enumerate(BODY_25.joints):
        share_right, share_wrong = absent[right, joint].mean(), absent[~right, joint].mean()
        if share_wrong - share_right > 0.1:
            print(f'  {name} absent from {share_wrong:.0%} of the wrong windows, '
                  f'{share_right:.0%} of the right ones')
    pairs = Counter((model.classes[a], model.classes[b])
                    for a, b in zip(later.labels[~right], predicted[~right]))
    print('confusions (true, predicted):', pairs.most_common(10))
    print('wrong windows per clip:', Counter(later.clips[~right].tolist()).most_common(10))


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
