# Simulator only: a person's true box in the rendered image.
string person_id
int32 u_min
int32 v_min
int32 u_max
int32 v_max
float32 visible_fraction      # visible pixels / pixels of the unoccluded, uncropped figure, [0, 1]
bool is_target
geometry_msgs/Point position  # true ground point in map
float32 distance_m            # true camera-centre distance to the body axis at torso height
