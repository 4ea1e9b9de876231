/**/vision_classifier:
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
    # When to answer 'unknown': 0 = the model file's fitted open-set score and threshold
    # (docs/openset.md); > 0 = when the best probability is below this; -1 = never.
    reject_threshold: 0.0
    # A stamp more than this many seconds before the newest one restarts the windows (the stream
    # started over, e.g. a looped replay); a smaller step back is dropped as out of order.
    max_gap: 1.0
    # Most frames the ring buffer holds whatever their stamps (bounded memory); the oldest go first.
    max_buffered_frames: 1000
    # Seconds of refined skeletons kept for /avar/enroll.
    enroll_buffer_duration: 30.0
    # Where /avar/enroll saves the model with the new class; loaded at start-up when it exists
    # and has the network of model_path. Empty = $ROS_HOME/avar_ros/vision_enrolled.npz.
    enrolled_model_path: ''
