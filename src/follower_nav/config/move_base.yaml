# Parameters of nodes/move_base (follower_nav's move_base; see docs/navigation.md).
global_frame: map                    # -, frame name: frame of goals, plans and the costmap
robot_base_frame: base_link          # -, frame name: robot base frame
controller_frequency_hz: 10.0        # Hz, [1, 100]: control loop and /cmd_vel rate while a goal is active
costmap_publish_frequency_hz: 1.0    # Hz, >= 0: ~costmap publishing rate (0: never)
transform_tolerance_s: 0.5           # s, > 0: an older map -> base_link stops the robot
odom_timeout_s: 0.5                  # s, > 0: an older /odom twist is replaced by the last command
scan_timeout_s: 1.0                  # s, > 0: a scan received longer ago stops the robot (zero /cmd_vel) while a goal is active (the follower stops it first)
scan_tf_timeout_s: 0.3               # s, > 0: wait this long for map -> laser at a scan's time (odometry tf arriving late under load)
planner_process: true                # -, {true, false}: global plans in a child process beside the control loop (false: inline, the loop waits for each search)
planner_frequency_hz: 1.0            # Hz, >= 0: replanning rate (0: only on a new goal or when blocked)
planner_patience_s: 5.0              # s, >= 0: planning may fail this long before the goal is aborted
controller_patience_s: 3.0           # s, >= 0: no safe command this long starts a recovery behaviour
oscillation_timeout_s: 3.0           # s, >= 0: no progress this long starts the next recovery behaviour (0: off)
oscillation_distance_m: 0.2          # m, >= 0: progress that resets the oscillation timer
oscillation_angle_rad: 1.0           # rad, > 0: a net turn this large is progress too (turning round on the spot)
recovery_behavior_enabled: true      # -, {true, false}: run the recovery behaviours before aborting
recovery_behaviors: [clear_costmap, back_up, rotate]   # -, list of {conservative_reset, clear_costmap, rotate, back_up}: tried in this order, one per stuck period
conservative_reset_dist_m: 3.0       # m, >= 0: the first clearing keeps obstacles this close to the robot
rotate_speed_radps: 1.0              # rad/s, > 0: in-place rotation speed of the rotate recovery
back_up_distance_m: 0.3              # m, >= 0: distance of the back-up recovery
back_up_speed_mps: 0.1               # m/s, > 0: speed of the back-up recovery
robot_radius_m: 0.25                 # m, > 0: robot radius the back-up recovery checks behind the robot
costmap:
  robot_radius_m: 0.3                # m, > 0: circular footprint (the simulator's 0.25 m robot + 0.05 m padding)
  footprint: []                      # m, convex polygon: [[x, y], ...] in base_link; overrides robot_radius_m when set
  inflation_radius_m: 0.55           # m, >= 0: costs are inflated this far from lethal cells
  cost_scaling_factor: 10.0          # 1/m, >= 0: decay of 252 exp(-k (d - inscribed)) outside the inscribed radius
  track_unknown_space: true          # -, {true, false}: unknown map cells stay unknown (255), else free
  inflate_unknown: false             # -, {true, false}: unknown cells take inflation costs below inscribed too
  obstacle_range_m: 2.5              # m, > 0: scan points farther than this are not marked
  raytrace_range_m: 3.0              # m, > 0: free space is cleared along beams up to this range
  min_obstacle_distance_m: 0.0       # m, >= 0: scan points closer to the sensor than this are not marked
global_planner:
  allow_unknown: true                # -, {true, false}: plan through unknown cells
  neutral_cost: 1.0                  # -, > 0: traversal weight of a free cell
  cost_factor: 3.0                   # -, >= 0: extra weight of a cell of cost 252 (linear in the cost)
  unknown_cost: 50.0                 # -, [0, 252]: costmap cost assumed for unknown cells
  goal_tolerance_m: 0.5              # m, >= 0: a blocked goal is moved to the nearest free cell this close
  start_escape_m: 0.5                # m, >= 0: a start inside inflation is moved to a free cell this close
  smooth_iterations: 30              # -, >= 0: gradient smoothing passes over the grid path
  smooth_weight_data: 0.2            # -, [0, 1]: pull of a point towards the grid path
  smooth_weight_smooth: 0.3          # -, [0, 0.5]: pull of a point towards its neighbours
  hierarchical_min_cells: 250000     # -, >= 1: larger grids are searched coarse-to-fine
  coarse_target_cells: 40000         # -, >= 1: cells of the coarse grid
  corridor_blocks: 1                 # -, >= 0: coarse path dilated by this many blocks for the fine search
local_planner:
  max_vel_x: 0.55                    # m/s, > 0: fastest forward speed (the paper's robot: 0.45-0.57 m/s)
  min_vel_x: 0.0                     # m/s, <= max_vel_x: slowest speed (negative allows reversing)
  max_vel_theta: 1.5                 # rad/s, > 0: fastest turn rate
  acc_lim_x: 1.0                     # m/s^2, > 0: linear acceleration limit
  acc_lim_theta: 2.5                 # rad/s^2, > 0: angular acceleration limit
  vx_samples: 9                      # -, >= 2: linear velocity samples in the dynamic window
  vth_samples: 21                    # -, >= 3: angular velocity samples in the dynamic window
  accel_samples: 2                   # -, >= 0: faster target speeds, up to max_vel_x, whose rollouts keep accelerating beyond the window (0: none; from rest the window's arcs alone let standing still win)
  sim_time_s: 1.6                    # s, > 0: rollout horizon
  sim_dt_s: 0.1                      # s, (0, sim_time_s]: rollout step
  robot_radius_m: 0.25               # m, > 0: circular footprint for collision checks (the simulator's robot)
  footprint: []                      # m, convex polygon: [[x, y], ...] in base_link; overrides robot_radius_m when set
  collision_padding_m: 0.05          # m, >= 0: margin around the footprint
  unknown_padding_m: 0.25            # m, >= 0: margin around obstacle points the static map does not explain (maybe a person out of the camera's view); <= collision_padding_m: off
  map_match_distance_m: 0.2          # m, >= 0: obstacle points this close to the static map's occupied cells are its walls (> the localisation error)
  path_distance_bias: 1.0            # 1/m, >= 0: weight of the rollout end's distance from the plan
  goal_distance_bias: 1.5            # 1/m, >= 0: weight of the rollout end's distance from the local goal
  heading_bias: 0.3                  # 1/rad, >= 0: weight of the heading error to the local goal
  occdist_scale: 0.6                 # -, >= 0: weight of obstacle proximity (0..1 per rollout)
  safe_distance_m: 0.35              # m, > 0: clearance beyond the footprint under which proximity costs
  lookahead_m: 1.0                   # m, >= max_vel_x * sim_time_s: local goal distance along the plan (the planner drives at most lookahead_m / sim_time_s)
  xy_goal_tolerance_m: 0.2           # m, > 0: goal position tolerance
  yaw_goal_tolerance_rad: 0.2        # rad, > 0: goal heading tolerance (>= pi: ignore the goal heading)
  latch_xy_goal_tolerance: true      # -, {true, false}: once within the xy tolerance, only rotate
  rotate_gain: 1.5                   # 1/s, > 0: in-place rotation speed per rad of heading error at the goal
