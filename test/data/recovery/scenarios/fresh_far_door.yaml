# Confirmation scenario (pred, written after the belief's second tuning was frozen): round a
# left-hand corner, past a doorway on the right 1.5 m on, through a doorway on the left 6 m
# on into a room.
name: fresh_far_door
description: Left turn, a near door on the right walked past, the far door on the left taken (confirmation)
map: ../maps/fresh_far_door.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [10.0, 0.0], [10.0, 7.0], [6.5, 7.0], [5.0, 9.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [5.0, 9.0]
  radius_m: 2.0
