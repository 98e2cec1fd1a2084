# Simulator only: the anonymous boxes of the people visible in one rendered frame, in
# random order (the ground_truth detector backend's input; see GroundTruthBox.msg).
std_msgs/Header header        # stamp and frame of the matching image
GroundTruthBox[] boxes
