# Confirmation scenario (issue 12): straight through a four-way crossing, then left.
name: fresh_cross
description: Straight through a crossing, then a left turn (confirmation)
map: ../maps/fresh_cross.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [15.0, 0.0], [15.0, 10.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.0, 10.5]
  radius_m: 2.0
