# The one refined skeleton of the tracked person.
std_msgs/Header header
bool is_3d
Skeleton skeleton
