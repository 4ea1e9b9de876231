/pose_refiner:
  ros__parameters:
    # Person selection: 'robust' (detected-joint quality + continuity) or 'thesis' (Algorithm 2).
    selection: robust
    # Seconds of the smoothing window (Algorithm 3; 5 frames at 30 fps, 3 at 15); 0 = none.
    smoothing_duration: 0.15
    # Detected joints a skeleton needs to be a candidate ('robust').
    min_joints: 8
    # Body sizes (RMS spread of the detected joints) the tracked person may move between frames.
    continuity_radius: 1.0
    # Keep the tracked person while its score >= margin x the best score.
    continuity_margin: 0.5
    # Frames with more detections are rejected as malformed.
    max_skeletons: 64
    # Seconds without a frame after which tracking and smoothing restart.
    max_gap: 1.0
