# follower_controller: the state machine of Section 3.6 (Figure 7), eq. 9/10 and the safety layer.
# Core keys are read by person_follower.control.ControllerConfig; node keys by nodes/follower_controller.

# --- recovery strategy
strategy: paper                  # -, {paper, lop_search, predictive, map_aware, belief}: recovery after a loss (paper = LOP -> LPP -> SEARCHING; belief = viewpoints chosen on the belief predictor's particles)
search_mode: strategy            # -, {strategy, rotate, random}: SEARCHING behaviour; strategy = the strategy's own (random for lop_search)
confidence_threshold: 0.5        # -, [0, 1]: prediction confidence from which predictive/map_aware skip the LOP

# --- eq. 9, TRACKING: V = k_tv (0.5 A - a), w = k_tw sign(u_c - c_u) (u_c - c_u)^2
k_tv: 85.0e-7                    # m/s/px^2, > 0: forward gain on the box-area error
k_tw: 258.8e-7                   # rad/s/px^2, > 0: turning gain on the squared box-centre offset
area_fraction: 0.5               # -, (0, 1): box area kept, as a fraction of the image area A (0.5 in the paper)

# --- eq. 10, LOP: V = k_lv * distance, w = k_lw * wrap(phi_t - theta_r)
k_lv: 1.0                        # 1/s, > 0: forward gain on the distance to the LOP
k_lw: 1.0                        # 1/s, > 0: turning gain on the heading error to the LOP
lop_turn_in_place_rad: 0.6       # rad, > 0: heading error above which the robot turns in place before moving
lop_mode: auto                   # -, {auto, direct, navigation}: LOP by eq. 10 (direct), by move_base, or eq. 10 until its straight line is blocked in the scan (auto; an unmapped return at the LOP is the target, not a block)

# --- robot limits and smoothing
max_linear_mps: 0.6              # m/s, > 0: largest forward speed
max_reverse_mps: 0.3             # m/s, >= 0: largest backward speed (eq. 9 backs off a too-close target)
max_angular_radps: 1.0           # rad/s, > 0: largest turn rate
max_linear_accel_mps2: 0.8       # m/s^2, > 0: largest rise in |v| per second
max_linear_decel_mps2: 1.5       # m/s^2, > 0: largest fall in |v| per second (stops below bypass it)
max_angular_accel_radps2: 2.0    # rad/s^2, > 0: largest change in w per second

# --- obstacles in /scan
stop_distance_m: 0.45            # m, > robot_half_width_m: obstacle this close ahead (behind when reversing) stops the robot
slow_distance_m: 1.0             # m, > stop_distance_m: speed limit falls linearly from max to 0 between this and stop_distance_m
robot_half_width_m: 0.25         # m, > 0: robot radius (round base): half width of the corridor checked for obstacles
clearance_margin_m: 0.05         # m, >= 0: no arc (v, w) may bring an obstacle closer than robot_half_width_m + this
avoid_turn_radps: 0.5            # rad/s, >= 0: turn away from an obstacle ahead, scaled 0 at slow_distance_m to this at stop_distance_m (0 = off)
person_clearance_m: 0.3          # m, >= 0: kept between the robot and every predicted person (0.2 m required + 0.1 m for prediction errors)
unmapped_clearance_m: 0.25       # m, >= 0: no arc may bring a scan return the map does not explain (an unknown obstacle, maybe a person the camera does not see) closer than robot_half_width_m + this (0.2 m required + 0.05 m for the arc's 0.05 m steps)
arm_length_m: 0.2                # m, >= 0: someone this close to the footprint on any side (a return the map does not explain, a predicted person) stops any translation, away from them too: the robot stands while they pass, turning in place only (a round base sweeps nobody); the issue's 0.2 m while moving (0 = off)
steer_max_radps: 0.6             # rad/s, >= 0: while following, an arc an unknown obstacle or a standing person limits may be steered up to this far from the law's turn, keeping the target in view (0 = off: stop and turn away)
steer_lookahead_s: 1.0           # s, > 0: the target must be in view from the pose this long along a steered arc
view_half_angle_rad: 0.45        # rad, (0, pi]: a steered arc keeps the target within this of the heading (the camera's 30 degrees less a margin)
map_match_distance_m: 0.2        # m, >= 0: a scan return this close to an occupied cell of /map is the map's wall (> the localisation error); without a map every return is a wall
person_radius_m: 0.25            # m, > 0: radius taken for a person (a camera track or a moving scan blob)
crossing_horizon_s: 2.0          # s, >= 0: people predicted at constant velocity this far ahead; the speed falls until nobody comes closer (0 = off)
scan_movers: true                # -, {true, false}: also predict person-sized moving blobs of the scan (the LiDAR sees all round, the camera 60 degrees)
approach_limit: true             # -, {true, false}: drive no faster than lets the robot stand (reacting within the watchdog's lead, braking at max_linear_decel_mps2) before a walker ahead, not walking away, who turns and walks straight at it reaches person_clearance_m (speed and separation monitoring)

# --- watchdog: zero velocity and STOPPED when an input would be older than its timeout by the time
#     the next zero command could reach the base: age + the period of the node's watch between the
#     cycles (watch_rate_hz; without it, the control period) + cmd_latency_s. The budgets count from
#     the data's stamps, the vision pipeline's latency included (docs/control.md, Session 14).
people_timeout_s: 0.3            # s, > 0: budget from the latest PersonArray's image stamp to a zero command at the base
odom_timeout_s: 0.3              # s, > 0: budget from the latest odometry's stamp to a zero command at the base; "pose" in reasons
scan_timeout_s: 0.3              # s, > 0: budget from the latest scan's stamp to a zero command at the base
localization_timeout_s: 0.3      # s, > 0: budget from the latest arrival of map -> odom on /tf (the localizer at its scan rate, or the simulator) to a zero command at the base; not watched when map -> odom never came on /tf (static) nor in the lockstep runner
input_slowdown_fraction: 0.65    # -, [0, 1]: an input aged (as above) past this fraction of its timeout lowers the speed and turn limits linearly to 0 at the timeout (1: no slowdown)
cmd_latency_s: 0.02              # s, [0, timeouts): a command's way from the cycle's clock reading to the base (the cycle's work, cmd_vel_mux; one 0.02 s simulator clock step)

# --- recovery
lost_timeout_s: 0.3              # s, > 0: target unseen this long (in fresh frames, by their image stamps: from the last with it to the newest without it) is lost
close_loss_distance_m: 1.0       # m, >= 0: lost closer than this goes LOP -> SEARCHING at once (the paper's 1 m)
lop_tolerance_m: 0.4             # m, > 0: LOP reached within this distance
lop_timeout_s: 15.0              # s, > 0: give up the LOP after this long
lpp_timeout_s: 30.0              # s, > 0: give up an LPP goal after this long
goal_update_distance_m: 0.5      # m, > 0: a new prediction re-sends the goal when it moved farther than this
repredict_period_s: 1.0          # s, > 0: re-ask the predictor this often while in LPP
viewpoint_period_s: 0.4          # s, > 0: belief strategy: re-choose the viewpoint this often while driving to one (>= 2 Hz)
goal_update_yaw_rad: 0.5         # rad, > 0: a viewpoint whose look direction turned more than this is re-sent
max_viewpoints: 6                # -, >= 1: belief strategy: viewpoints visited before searching
prediction_max_age_s: 2.0        # s, > 0: an older prediction (from the goal topic) is not used
search_angular_speed_radps: 0.6  # rad/s, > 0: turn rate while searching
search_linear_speed_mps: 0.3     # m/s, >= 0: forward speed of the random search's straight legs
random_min_drive_s: 1.0          # s, > 0: shortest straight leg of the random search
random_max_drive_s: 3.0          # s, >= random_min_drive_s: longest straight leg of the random search
search_timeout_s: 20.0           # s, > 0: SEARCHING gives up (STOPPED) after this long
random_seed: 0                   # -, >= 0: seed of the random search
restart_search_after_s: 1.0      # s, > 0: a restarted controller (respawn) whose target was acquired before searches when it is not in view this long

# --- who drives the base
stop_hold_s: 1.0                 # s, >= 0: STOPPED publishes zero velocity this long, then leaves /cmd_vel to other sources (INIT never publishes)
handover_hold_s: 0.25            # s, >= 0: the base keeps the controller's last command this long after navigation is given it (cmd_vel_mux.yaml's follower timeout_s); an input aging in that time makes the controller brake that command over navigation, later navigation's own motion (odometry) (0: odometry's only)

# --- node only (nodes/follower_controller)
rate_hz: 20.0                    # Hz, > 0: control and /cmd_vel publishing rate
watch_rate_hz: 50.0              # Hz, >= 0: the watchdog between the control cycles: a zero command as soon as an input's budget runs out, so that the cycle need not stop the robot a control period early (0 = none: the cycle judges with its own period)
people_topic: /target_identifier/people   # -, non-empty: PersonArray in map with the target flagged
people_age_from_stamp: true      # -, {true, false}: age people by their image stamp (false: by arrival, for unsynchronised clocks)
sensors_age_from_stamp: true     # -, {true, false}: age odometry and scans by their stamps (false: by arrival, for a driver that stamps on another clock)
odom_topic: /odom                # -, non-empty: nav_msgs/Odometry (freshness of odometry)
scan_topic: /scan                # -, non-empty: sensor_msgs/LaserScan for obstacles
cmd_vel_topic: /cmd_vel          # -, non-empty: geometry_msgs/Twist output (silent in LPP: move_base drives; silent when idle)
base_owner_topic: ''             # -, any: std_msgs/String naming who holds the base (cmd_vel_mux's ~active; '' = no mux)
mux_input: follower              # -, non-empty: this controller's input name in the mux (it stays silent while a higher one drives)
map_frame: map                   # -, non-empty: frame of the people positions and of the goals
base_frame: base_link            # -, non-empty: robot frame looked up in tf (map -> base_link)
tf_timeout_s: 0.05               # s, > 0: wait for map -> base_link in each cycle
tf_max_age_s: 1.0                # s, > 0: an older map -> base_link (dead localizer or base) counts as no pose
predict_service: /trajectory_predictor/predict   # -, any: person_follower/PredictTrajectory service ('' = not used)
predict_goal_topic: /trajectory_predictor/goal   # -, any: PoseStamped goal used when the service is unavailable ('' = not used)
service_timeout_s: 0.2           # s, > 0: wait for the predictor service before giving up for this cycle
move_base_action: move_base      # -, non-empty: move_base_msgs/MoveBaseAction server for LPP goals
