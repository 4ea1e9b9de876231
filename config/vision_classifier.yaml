/vision_classifier:
  ros__parameters:
    # Vision model .npz with its .json beside it; empty = share/avar_ros/models/vision_default.npz.
    model_path: ''
    # Inference path: 'numpy' (no torch, lean) or 'torch'.
    backend: numpy
    # Seconds of skeletons per window; 0 = from the model file.
    window_duration: 0.0
    # Seconds of stamp time between windows; 0 = from the model file (= the window duration).
    hop: 0.0
    # Fewest frames a window needs (0 = what the model was trained with); fewer: skipped and counted.
    min_frames: 0
    # Largest share of undetected joint entries in a window (legs behind a table alone are 0.4).
    max_missing_fraction: 0.7
    # Answer 'unknown' when the best probability is below this.
    reject_threshold: 0.0
