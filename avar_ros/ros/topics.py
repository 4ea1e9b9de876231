"""Default topic names of the pipeline (remap them with --ros-args -r old:=new)."""

OPENPOSE_SKELETONS = '/openpose/skeletons'
SPEECH_TRANSCRIPT = '/speech/transcript'
SPEECH_TEXT = '/speech/text'
REFINED_SKELETON = '/avar/skeleton'
VISION_PROBABILITIES = '/avar/vision/probabilities'
AUDIO_PROBABILITIES = '/avar/audio/probabilities'
ACTIVITY = '/avar/activity'
ACTIVITIES = '/avar/activities'  # latched class set (avar_msgs/ActivitySet)
ENROLL = '/avar/enroll'  # service avar_msgs/srv/Enroll on vision_node
GROUND_TRUTH = '/avar/ground_truth'
DIAGNOSTICS = '/diagnostics'
