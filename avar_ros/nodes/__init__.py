"""The rclpy nodes; each holds ROS plumbing only and delegates to avar_ros.core."""
