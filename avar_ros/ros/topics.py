"""Default topic names of the pipeline (remap them with --ros-args -r old:=new).

Relative, so that `--ros-args -r __ns:=/left` moves a whole pipeline into /left;
/diagnostics stays absolute, as ROS tools expect it.
"""

OPENPOSE_SKELETONS = 'openpose/skeletons'
SPEECH_TRANSCRIPT = 'speech/transcript'
SPEECH_TEXT = 'speech/text'
AUDIO = 'audio'
ROBOT_SPEAKING = 'robot/speaking'
REFINED_SKELETON = 'avar/skeleton'
VISION_PROBABILITIES = 'avar/vision/probabilities'
AUDIO_PROBABILITIES = 'avar/audio/probabilities'
ACTIVITY = 'avar/activity'
GROUND_TRUTH = 'avar/ground_truth'
ENROLL = 'avar/enroll'  # service avar_msgs/srv/Enroll on vision_node
DIAGNOSTICS = '/diagnostics'
MARKERS = 'avar/markers'
ACTIVITIES = 'avar/activities'
CLOCK = '/clock'
