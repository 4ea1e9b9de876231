# One model's answer over the activity classes.
# stamp = end of the evidence (last frame of the window / end of the utterance).
std_msgs/Header header
builtin_interfaces/Time window_start
# "vision" | "audio"
string source
string[] labels
# Same length as labels, sums to 1.
float32[] probabilities
# Argmax, or "unknown" when rejected.
string label
float32 confidence
