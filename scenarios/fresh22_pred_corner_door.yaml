# Confirmation scenario (pred, session 22, written after the change "a viewpoint the look reaches, within 1 m of
# the robot, is looked from here, not sent to move_base" (14cc4c6) was frozen, before any episode ran on it): the
# target turns right round a corner into a corridor south, then left through a door in its east wall into a room,
# and walks to the room's far corner (a door after a corner, the issue's first case).
name: fresh22_pred_corner_door
description: Right round a corner, then left through a door into a room (confirmation)
map: ../maps/fresh22_pred_corner_door.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [8.4, 0.0], [9.0, -1.0], [9.0, -5.5], [10.9, -5.5], [14.5, -7.5]]
    start_delay_s: 3.0
    shirt_rgb: [60, 120, 200]
    trouser_rgb: [45, 40, 35]
success:
  center: [14.5, -7.5]
  radius_m: 1.2
