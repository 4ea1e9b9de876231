# One detected person.
# -1 when unknown.
int32 person_id
# BODY_25 order, exactly 25 entries.
Keypoint[] keypoints
