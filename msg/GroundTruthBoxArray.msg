# Simulator only: the true boxes of the people visible in one rendered frame.
std_msgs/Header header        # stamp and frame of the matching image
GroundTruthBox[] boxes
