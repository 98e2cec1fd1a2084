# Parameters of nodes/simulator (the stage-free kinematic simulator).
scenario: ''                      # -, path: scenario YAML file (required; sim.launch sets it)
speed_factor: 1.0                 # -, > 0: simulated seconds per wall-clock second (1 = live)
physics_rate_hz: 50.0             # Hz, [10, 1000]: integration rate of robot and people
camera_rate_hz: 25.0              # Hz, [0, 60]: RGB-D frame rate, physics_rate_hz / n (0 disables the camera)
scan_rate_hz: 10.0                # Hz, [0, 40]: LiDAR scan rate (0 disables the scan)
odom_rate_hz: 50.0                # Hz, (0, 200]: /odom, odom -> base_link and ground-truth rate
publish_map_to_odom: true         # -, {true, false}: publish map -> odom (set false when a localizer runs)
cmd_vel_timeout_s: 0.5            # s, > 0: the base stops when /cmd_vel is older than this
odom_noise_translation: 0.0       # -, [0, 0.5]: odometry translation noise, fraction of the distance driven
odom_noise_rotation: 0.0          # -, [0, 0.5]: odometry rotation noise, fraction of the angle turned
scan_beams: 360                   # -, [8, 4096]: beams over 360 degrees
scan_range_min_m: 0.15            # m, > 0: shorter returns are reported as inf
scan_range_max_m: 8.0             # m, > scan_range_min_m: longer returns are reported as inf
scan_noise_std_m: 0.01            # m, >= 0: Gaussian range noise
depth_noise_std_m: 0.0            # m, >= 0: Gaussian noise on the depth image
depth_encoding: 32FC1             # -, {32FC1, 16UC1}: metres as float (NaN invalid) or millimetres (0 invalid)
camera_hfov_deg: 60.0             # deg, (10, 170]: horizontal field of view (the paper's Astra: 60)
camera_height_m: 1.47             # m, > 0: optical centre above the floor (the paper: 1.47)
seed: 0                           # -, >= 0: random seed of all noise
patience: waits                   # -, {waits, natural}: walkers wait for a robot left behind (as the scenario says), or never and at one natural speed
walker_speed_mps: 0.0             # m/s, [0, 3]: natural target's walking speed; 0 = drawn from 1.0-1.3 m/s with the seed
robot_max_linear_mps: 0.0         # m/s, >= 0: the base's top speed; 0 = the scenario's robot
robot_max_angular_radps: 0.0      # rad/s, >= 0: the base's top turn rate; 0 = the scenario's robot
robot_max_linear_accel_mps2: 0.0  # m/s^2, >= 0: the base's linear acceleration limit; 0 = the scenario's robot
robot_max_angular_accel_radps2: 0.0  # rad/s^2, >= 0: the base's angular acceleration limit; 0 = the scenario's robot
person_model: sprites             # -, {sprites, blocks}: people as photo-real sprites (the SSD sees them) or block figures
follower_state_topic: ''          # -, topic: while this FollowerState topic says INIT (or nothing yet), the target stays at its start past its start_delay_s, as the paper's target stood until learned ('' = the scenario's times as written; sim.launch sets /follower_controller/state)
