/**/fusion:
  ros__parameters:
    # Fusion model file (.npz); empty = the installed share/avar_ros/models/fusion_default.npz.
    # When it cannot be loaded the node falls back to untrained unit weights (logged, on /diagnostics).
    model_path: ''
    # Seconds before a window starts in which an utterance must have ended to be fused with it
    # (utterances that end inside the window always count).
    audio_memory: 5.0
    # Fused confidence below which the answer is 'unknown' (0 = never reject).
    reject_threshold: 0.0
    # Audio results kept for matching; the oldest go first.
    audio_buffer_size: 32
    # A vision or audio stamp more than this many seconds before the newest one empties the audio
    # buffer (the streams started over, e.g. a looped replay).
    max_gap: 1.0
    # Seconds a vision result may wait for an utterance that ended inside its window but has not
    # arrived yet (0 = answer at once). Costs up to this much latency while nobody speaks.
    audio_grace: 0.0
