"""Pure algorithms of avar_ros: numpy, torch, spaCy and fastText, never rclpy."""
