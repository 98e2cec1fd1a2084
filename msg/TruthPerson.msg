# Simulator truth for the judge only: one simulated person.
string person_id
bool is_target
geometry_msgs/Point position  # true ground point in map, m
geometry_msgs/Vector3 velocity  # true velocity in map, m/s
float32 height_m
