# Simulator truth for the judge only (evaluation/judge.py): a visible person's box in one
# rendered frame, with who it is. Never an input of the stack.
string person_id
bool is_target
int32 u_min
int32 v_min
int32 u_max
int32 v_max
float32 visible_fraction      # visible pixels / pixels of the unoccluded, uncropped figure, [0, 1]
geometry_msgs/Point position  # true ground point in map
float32 distance_m            # true camera-centre distance to the body axis
