# Parameters of nodes/target_identifier (paper Sections 3.2 and 3.3: position and identification).
detections_topic: /person_detector/detections         # -, non-empty: PersonArray from the detector
image_topic: /camera/rgb/image_raw                    # -, non-empty: colour image (bgr8, rgb8 or mono8)
depth_topic: /camera/depth_registered/image_raw       # -, non-empty: registered depth (32FC1 m or 16UC1 mm)
camera_info_topic: /camera/rgb/camera_info            # -, non-empty: intrinsics of the colour (= registered depth) image
follower_state_topic: /follower_controller/state      # -, non-empty: FollowerState for the expected-position gates
use_follower_state: true          # -, {true, false}: gate with the controller's last observed / predicted position
map_frame: map                    # -, non-empty: frame of the published positions
tf_timeout_s: 0.1                 # s, [0, 1]: wait this long for the camera -> map transform
max_depth_offset_s: 0.05          # s, [0, 1]: depth and colour frames this close in time belong together
max_pending_s: 0.5                # s, > 0: detections waiting for their images longer than this are dropped
identity_model: appearance       # -, {appearance, hsv}: the online appearance model (torso + legs colour, height, position; learned at INIT; ambiguous = not seen), or the paper's HSV range + gates (its baseline; see docs/perception.md)
# hsv model: the target's HSV range (OpenCV: H [0, 179], S and V [0, 255]; lower H > upper H wraps round red).
target_hsv_lower: [0, 0, 170]     # -, H [0, 179] S V [0, 255]: lower HSV bound (default: a white shirt)
target_hsv_upper: [179, 50, 255]  # -, H [0, 179] S V [0, 255]: upper HSV bound
learn_colour_at_start: false      # -, {true, false}: INIT: learn the range from the person centred within init_max_distance_m
learned_target: ''                # -, any: what INIT learned (the appearance model, or the colour and height), written by the node for its restart ('' at each launch)
init_frames: 10                   # -, [1, 300]: frames of that person sampled before the range is fixed
init_max_distance_m: 2.0          # m, > 0: INIT: the person must stand closer than this
init_center_tolerance: 0.25       # -, (0, 0.5]: INIT: |c_u - width/2| / width must be below this (about 16 deg off the axis)
learn_min_saturation: 60          # -, [0, 255]: INIT: pixels at least this saturated are chromatic
learn_hue_margin: 6               # -, [0, 90]: INIT: margin added to the learned hue band (OpenCV hue units)
learn_sv_margin: 30               # -, [0, 255]: INIT: margin added to the learned S and V bounds
# Torso ROI: columns as fractions of the box width; rows metres below the box top at the person's
# depth (box fractions when there is no depth or the head is cut off).
roi_left: 0.25                    # -, [0, 1): left edge of the torso ROI, fraction of the box width
roi_right: 0.75                   # -, (0, 1]: right edge, > roi_left
roi_top: 0.2                      # -, [0, 1): top edge without depth, fraction of the box height
roi_bottom: 0.45                  # -, (0, 1]: bottom edge without depth, > roi_top
roi_below_top_m: [0.35, 0.65]     # m, [0, 2]: with depth: torso rows from/to this far under the top of the head
kernel_size_px: 3                 # px, [1, 31]: structuring element of the dilation and erosion
dilate_iterations: 1              # -, [0, 10]: dilations of the colour mask
erode_iterations: 1               # -, [0, 10]: erosions of the colour mask (after the dilations)
min_blob_area_fraction: 0.05      # -, [0, 1]: colour blobs smaller than this fraction of the ROI are dropped
score_threshold: 0.3              # -, [0, 1]: minimum colour score of the target
# Gating (beyond the paper): where and how tall the target can be.
gate_radius_m: 0.7                # m, > 0: own gate radius around the last identified position
max_target_speed_mps: 1.5         # m/s, >= 0: the own gate grows this fast while the target is unseen
max_gate_radius_m: 4.0            # m, > 0: the own gate is dropped once it is larger than this
state_gate_radius_m: 1.5          # m, > 0: gate radius round the controller's LPP, and round its LOP + walking speed x time lost
follower_state_timeout_s: 1.0     # s, > 0: an older FollowerState is ignored
gate_timeout_s: 20.0              # s, > 0: no position gating once the target has been unseen this long
height_tolerance_m: 0.15          # m, > 0: a candidate taller or shorter than the target by more is rejected
height_learning_frames: 10        # -, [1, 1000]: target frames whose median height is taken as the target's
# Appearance model (identity_model: appearance; gate_radius_m .. height_tolerance_m above apply too).
legs_roi_left: 0.3                # -, [0, 1): left edge of the legs ROI, fraction of the box width
legs_roi_right: 0.7               # -, (0, 1]: right edge, > legs_roi_left
legs_roi_top: 0.62                # -, [0, 1): legs ROI top without depth, fraction of the box height
legs_roi_bottom: 0.8              # -, (0, 1]: legs ROI bottom without depth, > legs_roi_top
legs_roi_below_top_m: [1.05, 1.35] # m, [0, 3]: with depth: legs rows from/to this far under the top of the head
part_min_pixels: 40               # -, [1, 100000]: a body part with fewer own pixels (after the stride) is not seen
part_pixel_stride: 2              # px, [1, 8]: every n-th pixel of a part, in u and v, is described
model_learning_rate: 0.05         # -, (0, 1]: weight of a certain frame in the colour model (moving average)
model_height_learning_rate: 0.02  # -, (0, 1]: weight of a certain frame in the model's height
part_min_frames: 32               # -, [1, 1000]: a part first seen after INIT (legs below the image up close) is a cue once learned from this many certain frames (32: one gait cycle, 1.28 s at 25 Hz)
second_look_min_frames: 4         # -, [1, 1000]: a part's second look (the legs apart mid-stride, side-on at a turn) is a cue once learned from this many frames
second_look_z: 2.0                # -, >= 0: the target's continuing track with one part this unusual (colour z) while every other cue is sure: perhaps that part's second look
second_look_confirm_s: 1.3        # s, > 0: ... learned only if the same track shows the part's first look again, certain, within this (a gait cycle)
cue_floor_colour: 0.08            # -, (0, 1]: smallest spread of the target's own colour (Hellinger) distance
cue_floor_brightness: 0.06        # -, > 0: smallest spread of its brightness residual (log V)
cue_floor_gain: 0.15              # -, > 0: smallest spread of its light gain (|log|)
cue_floor_height_m: 0.04          # m, > 0: smallest spread of its height difference
cue_floor_feet_m: 0.05            # m, > 0: smallest spread of its feet's height above the floor (the box's bottom row at its depth, when in the image)
cue_stats_rate: 0.05              # -, (0, 1]: weight of a certain frame in the cue statistics
cue_z_max: 8.0                    # -, > 0: a cue's z-score is capped here (bounded evidence)
prior_cue_weight: 1.0             # -, > 0: initial weight of every cue's z-score in the log-odds
prior_intercept: 4.0              # -, any: initial log-odds of a candidate typical in every cue
cue_weight_bounds: [0.5, 4.0]     # -, 0 < low <= high: learned cue weights are kept within these
classifier_learning_rate: 0.02    # -, (0, 1]: SGD step of the online logistic combiner
classifier_l2: 0.0001             # -, >= 0: its L2 penalty
reid_probability: 0.8             # -, (0, 1): a new track must be at least this probable to become the target
keep_probability: 0.5             # -, (0, 1): the target's continuing track keeps the flag down to this
update_probability: 0.9           # -, (0, 1): the model learns only from frames at least this certain
ambiguity_margin: 2.0             # -, >= 0: log-odds; a second candidate this close: ambiguous, nobody chosen
continuity_bonus: 1.5             # -, >= 0: log-odds added to the target's continuing track
unverified_cue_z: 2.0             # -, >= 0: re-identification: z-score of a cue the model has and the candidate cannot show (legs below the image)
continuity_box_iou: 0.3           # -, [0, 1]: a continuing track seen without a map position must overlap the target's last box this much (IoU)
continuity_radius_m: 0.3          # m, > 0: a continuing track seen with a map position must be this near the map track's prediction (+ max_target_speed_mps x time unseen)
track_keep_s: 0.5                 # s, > 0: the continuing-track bonus lasts this long after the last sighting
reacquired_gap_s: 0.2             # s, > 0: the continuing track back after more than this unseen (the tracker's guess) must show the parts the model knows, as a new track must (a part it cannot show: unverified_cue_z)
drop_id_out_of_reach: true        # -, {true, false}: a sighting under the target's tracker id where the target cannot be (outside the continuity reach) ends that id as the target's continuing track; false: before session 17
prediction_horizon_s: 1.0         # s, >= 0: the target's map track is extrapolated at most this long
others_memory_s: 3.0              # s, >= 0: people seen with the target are remembered this long unseen
follow_others_after_loss: true    # -, {true, false}: after a loss (target unchosen > track_keep_s) people seen with the target stay remembered while seen (their map tracks follow their sightings, across a new tracker id); false: only the target's frames keep them (before session 13)
keep_explained_tracks: true       # -, {true, false}: after a loss, a new tracker id first seen nearer (in metres, inside their gate, the nearest candidate to them) a followed person seen with the target than the target takes over that person's map track: it is them while tracked; false: decided anew on every frame (before session 16)
follow_others_by_motion: true     # -, {true, false}: on the frames up to track_keep_s after the target's last choice, a followed person seen with the target keeps moving with the sightings of their tracker id that move as they do, not as the target did (motion_margin_mps); false: their track waits for the target's next certain frame (before session 21)
motion_window_s: 0.3              # s, > 0: a tracker id's velocity is fitted over its located sightings this long back (since its last gap longer than reacquired_gap_s; at least 3)
motion_margin_mps: 0.3            # m/s, >= 0: a sighting moves as a person seen with the target when its velocity is this much nearer theirs than the target's
overlap_margin_px: 4              # px, [0, 100]: boxes this close overlap: the frame is not used for learning
occlusion_iou: 0.5                # -, (0, 1]: the best box overlapping a look-alike's by this IoU: nobody chosen
merge_cover_fraction: 0.7         # -, (0, 1]: the best box covering this share of the last box of a look-alike unseen since (within track_keep_s): nobody chosen
behind_cover_fraction: 0.7        # -, [0, 1]: the best box with this share of it inside the box of a look-alike nearer the camera (passing behind it): nobody chosen; 0: off
reid_confirm_frames: 3            # -, [1, 25]: after a loss (unseen > track_keep_s) a new track is the target once it was the unambiguous choice on this many consecutive frames
lookalike_memory_s: 60.0          # s, >= 0: after a loss, while the target's legs are no cue, a new track that only its look can tell (not inside a gate of radius <= max_gate_radius_m) is not the target while a person seen alike to it and apart from it on a certain frame within this long looks as much like it (within ambiguity_margin); 0: off
max_person_width_m: 0.8           # m, > 0: a box wider than this at the person's surface depth may hold two people (the SSD merges people side by side): not the target, nothing learned (the widest sprite: 0.73 m)
unlocated_when_nobody_alike: true # -, {true, false}: after a loss, a person without a map position (beyond the depth's range, no valid depth) is judged by its look though gates are active, while nobody but the target looked like it (none remembered, none in the frame); false: refused by the gates (before session 19)
view_change_hold_s: 1.0           # s, [0, 5]: the target's continuing track, too unlike its model to keep (a turn shows another side), stays the target this long after its look last chose it while nobody else can be (seen on every frame since, within the continuity reach, apart from everyone, the only eligible person); nothing is learned from it; 0: off (before session 19)
view_change_max_z: 2.0            # -, >= 0: the view-change hold lasts only while the cues a turn does not change stay within this many standard deviations of the model (z of the shirt's colour, the height, the feet's height above the floor)
narrow_gate_rivals: true          # -, {true, false}: after a loss, the best candidate, a new track inside no gate of radius <= max_gate_radius_m, is not taken while another eligible candidate is inside one (the frame is ambiguous): a wide gate alone does not make a unique match; and of two ambiguous candidates both inside a narrow gate, the one farther inside it (as a fraction of its radius) is remembered as the other, not the one farther from the target's map track (stale after a loss); false: before session 22
oncoming_refusal_s: 10.0          # s, >= 0: after a loss, for this long after the target's last sighting, the best candidate, a new track whose tracker id walks against the target's last heading (oncoming_speed_mps), is not taken (it stays a rival for the ambiguity margin): to be the target it would have turned round unseen; 0: off (before session 22)
oncoming_speed_mps: 0.3           # m/s, > 0: ... walking against it: the id's fitted velocity (motion_window_s, at least 3 sightings) at least this fast against the unit vector of the target's last track velocity, itself at least this fast
# Depth -> position.
position_method: median           # -, {median, pcl}: per-axis median of the ROI points, or pcl voxel + outlier filter
min_depth_m: 0.3                  # m, > 0: nearer depth pixels are ignored
max_depth_m: 8.0                  # m, > min_depth_m: farther depth pixels are ignored
min_valid_pixels: 20              # -, >= 1: fewer valid depth pixels: the person has no position
pixel_stride: 2                   # px, [1, 16]: use every n-th ROI pixel in u and v
depth_band_m: 0.4                 # m, > 0: ROI depths farther than this from their median are not the person
claim_behind_m: 0.25              # m, > 0: a nearer person's pixels reach this far behind their surface (body depth)
voxel_size_m: 0.03                # m, >= 0: pcl: voxel grid leaf (0 = no voxel filter)
outlier_mean_k: 10                # -, [1, 100]: pcl: neighbours of the statistical outlier filter
outlier_std_mul: 1.0              # -, > 0: pcl: points beyond mean + this many std of neighbour distance are outliers
surface_to_axis_m: 0.15           # m, [0, 0.5]: from the clothes' surface to the body axis (simulator people: 0.2)
max_feet_height_m: 0.3            # m, > 0: box bottom farther from the floor at the measured depth: the depth is an occluder's
feet_margin_px: 10                # px, [0, 100]: a box ending closer than this to the image bottom is cut there (no feet check)
cut_slack_px: 30                  # px, [0, 200]: ... and one ending this close to it is cut there too when, at the person's depth, the image's bottom row is above the floor (the feet below the image: the SSD's boxes of a person cut by the image bottom end up to 52 px short of it, 99 % within 31)
