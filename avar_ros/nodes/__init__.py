"""The rclpy nodes; each holds ROS plumbing only and delegates to avar_ros.core."""

# (executable, parameter file in config/) of the pipeline nodes, in data-flow order (the RViz
# markers last): what the launch file, `avar demo` and `avar bench pipeline` start.
PIPELINE = (
    ('pose_refiner_node', 'pose_refiner.yaml'),
    ('vision_node', 'vision_classifier.yaml'),
    ('audio_node', 'audio_classifier.yaml'),
    ('fusion_node', 'fusion.yaml'),
    ('markers_node', 'markers.yaml'),
)
SIMULATOR = ('sensor_sim_node', 'sensor_sim.yaml')
# microphone audio -> transcripts, before audio_node: started by `avar demo --speech audio`
SPEECH = ('speech_node', 'speech_recognizer.yaml')
