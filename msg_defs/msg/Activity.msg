# The final answer on /avar/activity.
# stamp = stamp of the vision result it fuses (last frame of its window).
std_msgs/Header header
string label
float32 confidence
string[] labels
float32[] probabilities
bool used_audio
ActivityProbabilities vision
# Empty labels when no speech contributed.
ActivityProbabilities audio
