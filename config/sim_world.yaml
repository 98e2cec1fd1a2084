# What the stack is told about the simulator's world, not about a real one: an overlay of the
# defaults in config/ (each top-level key a node name, as config/robot_natural.yaml), laid over
# them by sim.launch and by the lockstep runner (evaluation/closed_loop.py StackConfig), before a
# robot profile. One place for each value, so that the ROS stack and the lockstep runner agree.
target_identifier:
  surface_to_axis_m: 0.2           # m, [0, 0.5]: clothes surface to body axis of the simulator's 0.22 m-radius people
