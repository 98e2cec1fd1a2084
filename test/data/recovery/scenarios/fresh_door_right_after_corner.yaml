# Confirmation scenario (pred, session 4, written after the belief's doorway lookback was
# frozen at 892b521): round a left-hand corner and, 2 m on, through a doorway in the
# right-hand wall into a room (door_after_corner's door is on the left).
name: fresh_door_right_after_corner
description: Left turn, then a door on the right within 2 m of the corner (confirmation)
map: ../maps/fresh_door_right_after_corner.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [10.1, 0.0], [10.1, 2.0], [12.5, 2.0], [14.5, 4.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [14.5, 4.5]
  radius_m: 1.5
