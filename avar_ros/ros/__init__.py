"""ROS plumbing shared by the nodes: QoS, message conversion, diagnostics, parameters."""
