"""avar_ros: audio-visual kitchen activity recognition for ROS 2."""
