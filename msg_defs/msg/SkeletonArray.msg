# One camera frame of the pose estimator: every detection, ghosts included.
# stamp = frame capture time, frame_id = camera frame.
std_msgs/Header header
# Keypoint layout, "BODY_25".
string model
bool is_3d
Skeleton[] skeletons
