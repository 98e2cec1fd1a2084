# nodes/trajectory_predictor: online target trajectory prediction (paper Section 3.4).
model: lr                          # -, {lr, lasso_cv, huber, vblr, constant_velocity, map_aware}: predictor; lr is the paper's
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
