# One body joint: metres in 3D skeletons, pixels in 2D ones (z = 0).
float32 x
float32 y
float32 z
# 0 = not detected (OpenPose writes zeros for missing joints).
float32 confidence
