# Tuning scenario (issue 12): across a hall with three exits, out by the north one;
# a natural walker.
name: tune_hall
description: A hall with three exits, leaving by the north one (tuning)
map: ../maps/tune_hall.yaml
duration_s: 80.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [9.0, 0.0], [14.5, 3.5], [14.5, 12.5]]
    segment_speeds_mps: [1.0, 0.9, 0.9]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.5, 12.5]
  radius_m: 2.0
