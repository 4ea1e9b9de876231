# One utterance from the speech recogniser.
# stamp = end of the utterance.
std_msgs/Header header
# Start of the utterance.
builtin_interfaces/Time start
string text
# Recogniser confidence, 1.0 when unknown.
float32 confidence
