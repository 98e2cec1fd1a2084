# Robot profile "natural": an overlay of the defaults in config/ for following natural
# walkers (1.0-1.3 m/s, who do not wait). Each top-level key is a node name; its keys
# replace that node's defaults. Loaded after the defaults by sim.launch (profile:=natural)
# and by the lockstep runner (tools/evaluate.py --profile natural, the default with
# --patience natural). The paper's robot drove 0.45-0.57 m/s: the default profile.
simulator:
  robot_max_linear_mps: 1.5          # m/s, > 0: the simulated base's top speed (overrides the scenario's robot)
  robot_max_angular_radps: 2.5       # rad/s, > 0: the simulated base's top turn rate
  robot_max_linear_accel_mps2: 1.5   # m/s^2, > 0: the simulated base's linear acceleration limit
  robot_max_angular_accel_radps2: 4.0  # rad/s^2, > 0: the simulated base's angular acceleration limit
follower_controller:
  max_linear_mps: 1.4                # m/s, > 0: eq. 9/10 speed limit (eq. 9 itself tops out at k_tv A / 2 = 1.3 m/s)
  max_angular_radps: 1.5             # rad/s, > 0: largest turn rate
  max_linear_accel_mps2: 1.0         # m/s^2, > 0: largest rise in |v| per second
  slow_distance_m: 1.4               # m, > stop_distance_m: obstacles slow the robot from this far (braking from 1.4 m/s)
move_base:
  local_planner:
    max_vel_x: 1.4                   # m/s, > 0: the local planner's top speed
    max_vel_theta: 2.0               # rad/s, > 0: the local planner's top turn rate
    acc_lim_x: 1.2                   # m/s^2, > 0: linear acceleration limit of the rollouts
    lookahead_m: 2.3                 # m, >= max_vel_x * sim_time_s: local goal distance along the plan (1.0 capped navigation at 0.62 m/s)
trajectory_predictor:
  belief:
    robot_speed_mps: 1.2             # m/s, > 0: the belief's estimate of the robot's travel speed to a viewpoint
