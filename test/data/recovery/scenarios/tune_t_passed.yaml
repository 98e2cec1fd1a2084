# Tuning scenario (issue 12): the target walks past a side branch and turns right at
# the corridor's end; a natural walker.
name: tune_t_passed
description: A side branch walked past, then a corner (tuning)
map: ../maps/tune_t_passed.yaml
duration_s: 80.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [15.0, 0.0], [15.0, -10.0]]
    segment_speeds_mps: [1.0, 0.9]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.0, -10.0]
  radius_m: 2.0
