# What the stack is told about the simulator's world, not about a real one: an overlay of the
# defaults in config/ (each top-level key a node name, as config/robot_natural.yaml), laid over
# them by sim.launch (perception.launch world:=) and by the lockstep runner (evaluation/closed_loop.py
# StackConfig), before a robot profile and under the args a launch is given. One place for each value,
# so that the ROS stack and the lockstep runner agree (the runner's episode options for the detector,
# PipelineOptions, default to these: test/unit/test_launch_params.py).
person_detector:
  backend: ground_truth            # -, {ssd, caffe, hog, ground_truth}: the simulator's boxes unless detector:=ssd
  gt_jitter_px: 2.0                # px, >= 0: std of the noise on each simulated box edge
target_identifier:
  surface_to_axis_m: 0.2           # m, [0, 0.5]: clothes surface to body axis of the simulator's 0.22 m-radius people
