# follower_nav rostests: the lab and corridor with nobody in them.
name: nav_corridor
description: Empty lab_corridor for navigation goals and localization (test/ros/nav_*.test)
map: ../../../maps/lab_corridor.yaml
duration_s: 600.0
robot:
  start: [-0.5, 0.0, 0.0]
  max_linear_mps: 1.0
people: []
