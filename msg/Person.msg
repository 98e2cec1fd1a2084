# One person seen by the camera: the detector's box, the identifier's colour
# score and target flag, and the position estimator's place in the map.
# SI units (REP 103); angles in radians.

int32 track_id                # tracker id, stable across frames; -1 when untracked
float32 confidence            # detector score, [0, 1]

# Bounding box in image pixels (u to the right, v down), inclusive corners.
int32 u_min
int32 v_min
int32 u_max
int32 v_max
float32 center_u              # c_u of the paper, px
float32 center_v              # c_v of the paper, px
float32 box_area_px           # a of eq. 9, px^2

float32 colour_score          # torso colour vs the target's, [0, 1]: hsv model: fraction of the torso ROI in the
                              # target's HSV range; appearance model: 1 - Hellinger distance of the histograms
float32 identity_score        # appearance model: probability that this is the target, [0, 1]; NaN when the
                              # person could not be the target (outside the gates, no own pixels...) or hsv model
bool is_target                # true for at most one person per array

bool has_position             # false when the box had no valid depth: position is then meaningless
geometry_msgs/Point position  # person's ground point in the PersonArray's header.frame_id (map)
float32 distance_m            # camera centre to person, eq. 2
float32 bearing_rad           # angle from the camera's optical axis, positive to the left (CCW)
float32 height_m              # top of the person above the floor from depth; NaN if unknown
