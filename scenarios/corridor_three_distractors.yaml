# Past the paper: three non-targets walking in the corridors while the robot follows
# the target along the paper's two-corner path.
name: corridor_three_distractors
description: Two-corner run with three walking non-targets in the corridors
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: oncoming
    path: [[6.3, 13.0], [6.3, -8.0]]       # walks down the corridor's east side, towards the robot
    speed_mps: 0.6
    start_delay_s: 6.0
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: ahead
    path: [[5.1, 3.0], [5.1, 12.5]]        # walks up the corridor's west side ahead of the target
    speed_mps: 0.5
    start_delay_s: 18.0
    shirt_rgb: [40, 90, 200]
    trouser_rgb: [90, 70, 50]
  - id: crossing_far
    path: [[12.8, 13.7], [7.0, 13.7], [7.0, 14.8], [12.8, 14.8]]   # strolls in the far corridor
    speed_mps: 0.5
    start_delay_s: 20.0
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [40, 40, 40]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
