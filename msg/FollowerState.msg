# The follower controller's state machine (paper Section 3.6, Figure 7).
uint8 INIT=0
uint8 TRACKING=1
uint8 LOP=2                   # going to the last observed position
uint8 LPP=3                   # going to the last predicted position (or the secondary goal)
uint8 SEARCHING=4             # rotating and scanning
uint8 STOPPED=5               # search timed out or inputs failed: zero velocity

std_msgs/Header header
uint8 state
string state_name
uint8 previous_state
string reason                 # why the last transition happened
string strategy               # recovery strategy in use (paper, lop_search, predictive, ...)
bool target_visible
geometry_msgs/PoseStamped target_pose          # latest target pose in map (orientation: heading of motion)
bool has_last_observed
geometry_msgs/Point last_observed_position     # LOP, in map
bool has_last_predicted
geometry_msgs/Point last_predicted_position    # LPP or the secondary goal actually used, in map
bool has_goal
geometry_msgs/Point goal                       # goal currently sent to follower_nav, in map
float64 time_lost_s           # seconds since the target was last seen; 0 while tracking
float64 time_in_state_s       # seconds since the last transition
