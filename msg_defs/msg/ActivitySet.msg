# The current class set of the pipeline, latched (transient local) on /avar/activities by vision_node.
# Published at start-up and after every enrolment, so audio_node and fusion_node follow new classes.
std_msgs/Header header
string[] labels             # class labels in the model's order
string[] verbs              # the verb that names each class (audio side), same length as labels
string[] synonyms           # per class, comma-separated synonyms ("" for none), same length as labels
