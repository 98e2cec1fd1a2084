# Simulator truth for the judge only: the labelled boxes of the people visible in one
# rendered frame (/sim/ground_truth/labelled_boxes).
std_msgs/Header header        # stamp and frame of the matching image
TruthBox[] boxes
