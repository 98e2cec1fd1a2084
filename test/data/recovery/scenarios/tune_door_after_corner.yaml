# Tuning scenario (issue 12): the target turns left at the corner and 2 m on walks
# through a doorway into a room; a natural walker (it does not wait for the robot).
name: tune_door_after_corner
description: Door just after a corner (tuning)
map: ../maps/tune_door_after_corner.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.0, 0.0], [11.0, 3.1], [15.0, 3.1], [15.5, 6.5]]
    segment_speeds_mps: [1.0, 0.9, 0.9, 0.6]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.5, 6.5]
  radius_m: 2.0
