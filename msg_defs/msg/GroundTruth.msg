# Ground-truth activity of a replayed recording (published by sensor_sim for scoring, never by a model).
# stamp = stamp of the frame it labels.
std_msgs/Header header
# Activity label, or "" between activities.
string label
