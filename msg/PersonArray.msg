# All people seen in one camera frame.
# header.stamp is the colour image's stamp: the time of the boxes; header.frame_id the frame of the
# positions (map once the position estimator has run, the camera frame before).
std_msgs/Header header
time depth_stamp              # the depth frame's stamp the positions were measured in (target_identifier;
                              # up to its ~max_depth_offset_s from header.stamp); zero without depth. A watchdog
                              # ages the people by the older of the two.
Person[] people
int32 target_index            # index into people of the target; -1 when the target is not seen
bool target_ambiguous         # two people were too alike to choose between: target_index is -1 and the
                              # target counts as not seen (no guess)
uint32 image_width            # px, for the control law's A = width * height
uint32 image_height           # px
