"""Pose refinement: person selection (filtering) and temporal smoothing."""
