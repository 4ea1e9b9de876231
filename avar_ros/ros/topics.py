"""Default topic names of the pipeline (remap them with --ros-args -r old:=new)."""

OPENPOSE_SKELETONS = '/openpose/skeletons'
SPEECH_TRANSCRIPT = '/speech/transcript'
SPEECH_TEXT = '/speech/text'
AUDIO = '/audio'
ROBOT_SPEAKING = '/robot/speaking'
REFINED_SKELETON = '/avar/skeleton'
VISION_PROBABILITIES = '/avar/vision/probabilities'
AUDIO_PROBABILITIES = '/avar/audio/probabilities'
ACTIVITY = '/avar/activity'
GROUND_TRUTH = '/avar/ground_truth'
DIAGNOSTICS = '/diagnostics'
ACTIVITIES = '/avar/activities'
