# Confirmation scenario (pred, session 9, written after 66b1dd1 was frozen); a natural walker
# (it does not wait for the robot) turns right into a dead-end corridor and stands 1.2 m from its end.
name: fresh9_dead_end_right
description: Right turn into a dead end, the target stands near its end (confirmation)
map: ../maps/fresh9_dead_end_right.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [13.0, 0.0], [13.0, -5.8]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [13.0, -5.8]
  radius_m: 1.5
