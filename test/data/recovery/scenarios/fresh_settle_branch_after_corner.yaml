# Confirmation scenario (pred, session 6, written after loss_settle_s was frozen at 9aa885f);
# a natural walker (it does not wait for the robot).
name: fresh_settle_branch_after_corner
description: Left turn, then a side corridor on the right 2.8 m on (confirmation)
map: ../maps/fresh_settle_branch_after_corner.yaml
duration_s: 70.0
robot:
  start: [-1.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[0.5, 0.0], [11.0, 0.0], [11.0, 3.8], [18.5, 3.8]]
    start_delay_s: 3.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [18.5, 3.8]
  radius_m: 1.5
