# Confirmation scenario (pred, written after the belief's second tuning was frozen): into a
# junction with three exits, out by the left one, which bends left again 4 m on.
name: fresh_three_exits
description: A junction with three exits, the left one taken, then left again (confirmation)
map: ../maps/fresh_three_exits.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [10.5, 0.0], [10.5, 5.75], [4.0, 5.75]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [4.0, 5.75]
  radius_m: 1.5
