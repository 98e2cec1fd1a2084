# Session 20 confirmation of the box flow's catch-up and held box size (helper sim), written after the
# flow was tuned on test/ros/scenarios/ssd_walkers.yaml and before its first episode: a standing robot
# in the lab, people walking diagonally, across at about 3.4 and 5.6 m, away from it and back, faster than
# ssd_walkers' and in other clothes. Measured in lockstep at fixed detector latencies (docs/simulation.md,
# "Session 20"); not a follow scenario (no target), so kept beside ssd_walkers, not in scenarios/.
name: fresh20_sim_walkers
description: Walkers at 1-6 m in front of a standing robot, for the published boxes' recall under detector latency
map: ../../../maps/lab_corridor.yaml
duration_s: 60.0
robot:
  start: [-2.2, 0.6, 0.0]
people:
  - id: diagonal
    path: [[3.6, 1.8], [0.0, -1.6], [3.6, 1.8], [0.0, -1.6]]
    speed_mps: 1.0
    shirt_rgb: [230, 200, 60]
    trouser_rgb: [40, 40, 45]
  - id: crossing_mid
    path: [[1.2, 1.9], [1.2, -1.8], [1.2, 1.9], [1.2, -1.8]]
    speed_mps: 1.1
    start_delay_s: 1.0
    shirt_rgb: [120, 60, 160]
    trouser_rgb: [70, 90, 120]
  - id: crossing_back
    path: [[3.4, -2.2], [3.4, 2.2], [3.4, -2.2], [3.4, 2.2]]
    speed_mps: 0.9
    shirt_rgb: [250, 130, 40]
    trouser_rgb: [20, 25, 30]
  - id: receding
    path: [[-0.8, 1.4], [3.8, 1.4], [-0.8, 1.4], [3.8, 1.4]]
    speed_mps: 0.7
    start_delay_s: 3.0
    shirt_rgb: [90, 90, 90]
    trouser_rgb: [150, 130, 100]
