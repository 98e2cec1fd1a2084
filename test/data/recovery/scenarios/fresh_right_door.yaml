# Confirmation scenario (issue 12, written after the tuning was frozen): round a right-hand
# corner, 2.5 m on through a doorway on the left into a room.
name: fresh_right_door
description: Right turn, then a door on the left (confirmation)
map: ../maps/fresh_right_door.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [10.0, 0.0], [10.0, -4.1], [14.0, -4.1], [15.0, -7.0]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.0, -7.0]
  radius_m: 2.0
