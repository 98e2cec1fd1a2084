# Parameters of nodes/localizer (amcl-compatible names; see docs/navigation.md).
global_frame_id: map          # -, frame name: frame of the map and of amcl_pose
odom_frame_id: odom           # -, frame name: odometry frame (the localizer publishes map -> odom)
base_frame_id: base_link      # -, frame name: robot base frame
transform_tolerance: 0.3      # s, >= 0: map -> odom is post-dated this far past its scan, or past when it was filtered if later (> scan period + latency)
tf_timeout_s: 0.3             # s, > 0: how long to wait for odom -> base_link at a scan's time (late under load)
startup_backdate_s: 10.0      # s, >= 0: on a fresh start the first map -> odom is also stamped this long before its scan (images and scans taken during start-up transform; 10 s is tf's buffer)
tf_broadcast: true            # -, {true, false}: publish map -> odom
initial_pose_x: -0.5          # m, any: initial pose x in map (the scenarios' robot start)
initial_pose_y: 0.0           # m, any: initial pose y in map
initial_pose_a: 0.0           # rad, any: initial yaw in map
initial_cov_xx: 0.25          # m^2, >= 0: initial variance of x
initial_cov_yy: 0.25          # m^2, >= 0: initial variance of y
initial_cov_aa: 0.0685        # rad^2, >= 0: initial variance of yaw ((pi/12)^2)
seed: 0                       # -, >= 0: random seed of the filter
save_pose_period_s: 1.0       # s, >= 0: the estimate is saved into initial_pose_*/initial_cov_* this often, for a restart (0: never)
saved_odom_pose: []           # -, [] or [x, y, yaw]: odometry at the saved pose (written by the localizer; [] at each launch)
min_particles: 500            # -, [1, max_particles]: fewest particles KLD sampling keeps
max_particles: 2000           # -, >= min_particles: most particles (and the count after an initial pose)
kld_err: 0.01                 # -, (0, 1): KLD bound on the error between true and estimated distribution
kld_z: 0.99                   # -, (0, 1): upper standard normal quantile of the KLD bound
odom_alpha1: 0.02             # -, >= 0: rotation noise from rotation (matches the simulator's odometry)
odom_alpha2: 0.02             # -, >= 0: rotation noise from translation
odom_alpha3: 0.02             # -, >= 0: translation noise from translation
odom_alpha4: 0.02             # -, >= 0: translation noise from rotation
update_min_d: 0.2             # m, >= 0: translation before a filter update (amcl default)
update_min_a: 0.2             # rad, >= 0: rotation before a filter update
resample_interval: 2          # -, >= 1: filter updates between resamplings (amcl default)
laser_model_type: likelihood_field   # -, {likelihood_field, likelihood_field_prob}: amcl's sum of cubes, or the product of beam probabilities
laser_max_beams: 120          # -, >= 2: beams used per scan (evenly spaced; 120 of 360 holds the corridor)
laser_z_hit: 0.95             # -, [0, 1]: weight of the Gaussian hit part
laser_z_rand: 0.05            # -, [0, 1]: weight of the uniform random part
laser_sigma_hit: 0.2          # m, > 0: standard deviation of the hit part
laser_likelihood_max_dist: 2.0   # m, > 0: distance to obstacles beyond which the field is flat
laser_min_range: -1.0         # m, any: shorter beams are ignored (<= 0: the scan's range_min)
laser_max_range: -1.0         # m, any: beams at or beyond are ignored (<= 0: the scan's range_max)
recovery_alpha_slow: 0.0      # -, [0, 1]: slow average of the weight (0 disables random particles)
recovery_alpha_fast: 0.0      # -, [0, 1]: fast average of the weight
bin_size_xy_m: 0.5            # m, > 0: KLD and clustering histogram cell size in x and y
bin_size_yaw_rad: 0.1745      # rad, > 0: KLD and clustering histogram cell size in yaw (10 deg)
