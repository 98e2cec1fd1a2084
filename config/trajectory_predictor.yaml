# nodes/trajectory_predictor: online target trajectory prediction (paper Section 3.4).
model: cv_map                      # -, {lr, lasso_cv, huber, vblr, constant_velocity, lr_map, cv_map, map_aware, belief}: predictor; cv_map (constant velocity, eq. 7's hold only before a wall) is the default, lr the paper's (lr_map: its LR held only before a wall)
frame_id: map                      # -, any: frame the people positions and the map must be in
history_size: 50                   # samples, [3, 1000]: m of eq. 4, target positions the fit uses
min_sample_interval_s: 0.1         # s, [0, 1]: keep at most one target position per interval (0 keeps every frame)
max_gap_s: 3.0                     # s, > 0: a target seen again after a longer gap starts a fresh history
min_points: 10                     # samples, [3, 1000]: fewest stored positions to predict from
num_predicted: 100                 # points, [1, 10000]: n of eq. 8 (2m in the paper), at the history's sampling interval
hold_index: 5                      # -, [0, num_predicted): eq. 7 holds the dominant axis at its value from this point on
axis_constraint: true              # -, {true, false}: apply the axis constraint of eq. 7 (regression models)
goal_clearance_m: 0.2              # m, [0, 2]: a goal must be this far from occupied or unknown cells
check_whole_path: false            # -, {true, false}: also refuse an LPP reached through a wall (the paper checks the LPP only)
confidence_residual_scale_m: 0.1   # m, > 0: regression confidence = exp(-rms fit residual / this)
constant_velocity_window_s: 1.0    # s, > 0: the constant_velocity model fits a line to this last stretch
lost_timeout_s: 1.0                # s, > 0: no people message for this long while tracking counts as losing the target
predict_on_loss: true              # -, {true, false}: predict and publish automatically when the target is lost
depth_topic: /camera/depth_registered/image_raw    # -, any: belief model: depth image (16UC1 mm or 32FC1 m) whose frames without the target thin the belief ('' = none)
camera_info_topic: /camera/depth_registered/camera_info   # -, any: belief model: intrinsics of the depth image
scan_topic: /scan                                  # -, any: belief model: sensor_msgs/LaserScan: while the target is lost, no viewpoint where it shows someone standing that the map does not explain (and, with belief/scan_detection_probability > 0, its beams thin the belief) ('' = none)
base_frame: base_link              # -, any: belief model: robot frame, for the viewpoints when no depth frame gave the camera's pose
view_band_rows: 10                 # px, [0, 240]: belief model: the depth image's rows cy +- this give each column's first surface
view_column_step: 4                # px, [1, 64]: belief model: every this many depth image columns are used
frame_match_tolerance_s: 0.005     # s, [0, 0.1]: belief model: a depth frame thins the belief when the identifier's people message of the same frame (stamps this close) has no target
tf_timeout_s: 0.05                 # s, > 0: belief model: wait this long for the camera's pose in tf
particles_rate_hz: 2.0             # Hz, > 0: belief model: ~particles publishing rate while the target is lost
belief_predict_rate_hz: 2.5        # Hz, > 0: belief model: the belief's prediction (its viewpoint) is recomputed this often while the target is lost; ~predict answers with the latest
map_aware:                         # -, any: parameters of the map_aware predictor
  graph_resolution_m: 0.1          # m, [0.05, 0.5]: cell size of the free-space graph
  body_clearance_m: 0.15           # m, [0, 1]: cells closer than this to a wall are not walkable
  comfort_clearance_m: 0.6         # m, [0, 2]: steps closer than this to a wall cost more (people walk mid-corridor)
  wall_cost_gain: 2.0              # -, [0, 10]: extra cost per metre of a step touching a wall
  velocity_window_s: 1.0           # s, > 0: line fit over this last stretch gives the speed and heading
  min_speed_mps: 0.1               # m/s, [0, 1]: slower targets are predicted to stay where they are
  max_curvature_per_m: 1.0         # 1/m, [0, 5]: bound on the turn rate carried on from the history
  max_extra_turn_rad: 0.785        # rad, [0, 3.14]: a turn in progress is carried on by at most this much
  heading_lookahead_m: 3.0         # m, > 0: length of a branch's path compared with the heading
  heading_concentration: 4.0       # -, [0, 50]: how sharply heading agreement ranks the branches
  max_hypotheses: 4                # -, [1, 20]: ranked goal hypotheses kept
  frontier_band_m: 0.3             # m, > 0: cells this close to the walked horizon distance end a branch
  min_branch_length_m: 0.5         # m, [0, 10]: dead ends shallower than this are corners, not branches
  max_start_offset_m: 1.0          # m, > 0: the target must be this close to walkable free space
belief:                            # -, any: parameters of the belief predictor (particles of the lost target, src/person_follower/prediction/belief.py)
  num_particles: 2000              # -, [100, 20000]: particles of the belief
  step_s: 0.1                      # s, > 0: longest step of the particles' walk
  velocity_window_s: 1.0           # s, > 0: the seed's velocity is a line fit over this last stretch of the track
  heading_window_s: 0.25           # s, > 0: ... and its heading a line fit over this newest stretch (a turn in progress goes on along it)
  seed_position_std_m: 0.1         # m, >= 0: spread of the seed round the last observed position
  seed_heading_std_rad: 0.2        # rad, >= 0: spread of the seed's heading round the track's
  seed_speed_std_fraction: 0.2     # -, >= 0: spread of the seed's speed, as a fraction of the track's
  random_heading_fraction: 0.02    # -, [0, 1]: particles seeded with any heading (the target turned back)
  stop_fraction: 0.02              # -, [0, 1]: particles that stop walking (the target waits)
  stop_rate_per_s: 0.0067          # 1/s, >= 0: a walking particle stops at this rate (real pedestrians, ETH/UCY train splits in test/data/eth_ucy: 11 stops of >= 0.8 s in 1644 s of walking; belief_rates.py)
  dwell_mean_s: 2.7                # s, > 0: ... and stands an exponentially distributed time of this mean, then walks on (the same stops: 27.2 s standing, 10 seen to end, 1 still standing at the track's end)
  standing_speed_mps: 0.15         # m/s, >= 0: a slower track is a standing target: headings anywhere
  walking_speed_mps: 0.8           # m/s, > 0: mean speed at which a standing target may start walking
  max_speed_mps: 3.0               # m/s, > 0: no particle walks faster
  heading_diffusion_rad: 0.1       # rad/sqrt(s), >= 0: random walk of each particle's heading
  speed_diffusion_mps: 0.05        # m/s/sqrt(s), >= 0: random walk of each particle's speed
  speed_relaxation_s: 2.0          # s, > 0: a particle's speed returns to its own walking speed in about this time
  body_clearance_m: 0.2            # m, >= 0: a particle's centre keeps this far from walls
  wall_comfort_m: 0.5              # m, > body_clearance_m: closer than this to a wall, a heading turns along it
  opening_range_m: 3.0             # m, > 0: a side direction free this far is an opening (doorway, branch; farther than a wide corridor is wide)
  branch_probability: 0.35         # -, [0, 1]: chance that a particle turns into a side opening as it appears
  dead_end_stop_probability: 0.8   # -, [0, 1]: a particle stuck against a wall with the free space going on nowhere within 90 deg of its heading (a corridor's end, a room's far corner) stops there with this chance (the walker reached where it went); else it turns round
  opening_lookback_m: 1.0          # m, >= 0: at the loss, an opening beside the target that was not beside it somewhere on its last this many metres is still appearing (it may turn in)
  detection_probability: 0.85      # -, [0, 1]: a target in the camera's view is found with this chance (the weight of what was seen drops by it)
  person_height_max_m: 1.95        # m, > 0: the tallest person looked for (adults up to about the 99th percentile): nearer than where such a head leaves the image (from the camera's fy, cy and height), a frame refutes nothing
  reidentify_legs_height_m: 0.5    # m, >= 0: a new track is re-identified only with its legs in the image down to this height above the floor (the identifier's legs region lies 1.05-1.35 m under the head top: 0.40-0.70 m for a 1.75 m person; measured: legs described from 2.16 m, not from 2.14 m); a viewpoint gets no credit for floor nearer than where the image's bottom row reaches it, nor is the LOP driven to first from nearer (0: no such limit)
  person_half_width_m: 0.25        # m, >= 0: half a person's body width: a person not whole inside the image's columns is not counted as seen by a frame, nor credited to a viewpoint's look
  occlusion_margin_m: 0.1          # m, >= 0: a person must stand this far in front of the surface a column saw
  unidentified_person_radius_m: 0.6   # m, >= 0: round a person the frame showed but the identifier did not take for the target (perhaps the target, unrecognised), the frame refutes nothing
  scan_detection_probability: 0.0  # -, [0, 1]: a person where the laser's beams went on past would have returned them with this chance (the weight there drops by it each scan; 0, as shipped: the scan does not thin the belief, measured worse on fresh15_alcove_wait and fresh13_office at 0.9, docs/prediction.md session 16)
  scan_person_radius_m: 0.2        # m, > 0: radius of a person's body at the laser's height: the beams across it must all have gone on past its near side
  scan_margin_m: 0.1               # m, >= 0: ... by at least this much (range noise, a body not round)
  scan_range_m: 6.0                # m, > 0: the scan thins the belief only this near the laser (and within the laser's own range)
  scan_wait_s: 0.3                 # s, >= 0: a scan waits up to this long for the camera frames of its time before it thins the belief (the belief walks forward only)
  scan_map_match_m: 0.2            # m, >= 0: a scan return this close to a wall or unknown cell of /map is the map's (as the follower's map_match_distance_m); farther, something the map does not have (a person, maybe the target)
  scan_blocked_radius_m: 0.6       # m, >= 0: no viewpoint this close to such a return of the latest scan that stands (the robot's 0.35 m and a person's 0.25 m: touching): the robot cannot stand there (0.8 m, with an arm's length, lost fresh15_alcove_wait episode 1 with a bystander standing in the alcove)
  scan_standing_s: 1.0             # s, >= 0: ... stands: a scan this much older or more returned from there too (within scan_person_radius_m); someone walking is not in the way for long
  min_range_m: 0.5                 # m, >= 0: the camera finds people from this depth
  max_range_m: 7.0                 # m, > min_range_m: ... up to this depth
  resample_fraction: 0.5           # -, [0, 1]: resample when the effective sample size falls below this fraction
  forecast_particles: 400          # -, >= 1: particles walked ahead for the predicted path and the viewpoints
  forecast_horizon_s: 8.0          # s, > 0: how far ahead viewpoints look at the belief
  forecast_period_s: 0.5           # s, > 0: spacing of the forecast snapshots
  forecast_step_s: 0.25            # s, > 0: longest step of a forecast's walk
  exhausted_evidence: 0.02         # -, [0, 1]: with less of the seeded belief left unrefuted, the belief is re-seeded (max_reseeds times, then it gives no prediction)
  max_reseeds: 3                   # -, [0, 100]: re-seeds of an exhausted belief in one loss, from the last observed position with the spreads below
  reseed_any_heading_fraction: 0.5 # -, [0, 1]: re-seed: particles with any heading
  reseed_heading_std_rad: 0.8      # rad, >= 0: re-seed: spread of the others' heading round the track's
  reseed_speed_std_fraction: 0.4   # -, >= 0: re-seed: spread of the speed round the track's (walking_speed_mps for a standing track)
  reseed_stop_fraction: 0.5        # -, [0, 1]: re-seed: particles that stopped at a time drawn uniformly since the loss
  loss_settle_s: 0.3               # s, >= 0: frames this soon after the last sighting (the follower's lost_timeout_s) thin the seed but are not evidence against it (the target was lost because it went out of view)
  robot_speed_mps: 0.5             # m/s, > 0: the robot's travel speed, for a viewpoint's travel time
  robot_turn_radps: 0.8            # rad/s, > 0: the robot's turn rate, for the time to look the right way
  robot_clearance_m: 0.35          # m, >= 0: routes to the viewpoints keep this far from walls
  viewpoint_clearance_m: 0.5       # m, >= 0: a viewpoint keeps this far from walls (where the planner can take the robot)
  graph_resolution_m: 0.2          # m, > 0: cell of the free-space graph the routes are found on
  candidate_spacing_m: 0.75        # m, > 0: spacing of the lattice of candidate viewpoints
  bin_cell_m: 0.5                  # m, > 0: the particles are counted by patches of floor this size for the viewpoints
  max_travel_m: 20.0               # m, > 0: farthest viewpoint considered (along the route)
  camera_fov_rad: 1.047            # rad, > 0: the camera's horizontal field of view before its first frame (then the frame's own columns)
  viewpoint_overhead_s: 3.0        # s, > 0: a viewpoint's score is mass / (travel + turn time + this): a look costs time too
  hysteresis: 1.3                  # -, >= 1: a new viewpoint must score this much better than the current one
  release_distance_m: 0.5          # m, > 0: ... unless the robot is this close to it, looking its way (reached)
  near_last_seen_radius_m: 1.0     # m, > 0: "still near the LOP": within this of it when the robot gets there
  seed: 0                          # -, >= 0: seed of the belief's random numbers
