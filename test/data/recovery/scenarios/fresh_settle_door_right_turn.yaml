# Confirmation scenario (pred, session 6, written after loss_settle_s was frozen at 9aa885f);
# a natural walker (it does not wait for the robot).
name: fresh_settle_door_right_turn
description: Right turn, then a door on the left 2.3 m on (confirmation)
map: ../maps/fresh_settle_door_right_turn.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.0, 0.0], [11.0, -3.3], [15.0, -3.3], [16.0, -6.5]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [16.0, -6.5]
  radius_m: 1.5
