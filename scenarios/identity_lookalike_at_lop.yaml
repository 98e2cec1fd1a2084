# Issue 13: the target turns corner 1 and walks on north; a look-alike (the target's
# shirt, brown trousers, 7 cm shorter) stands just past the corner, beside the last
# observed position, and is the first person the robot sees when it gets there.
name: identity_lookalike_at_lop
description: A look-alike stands at the last observed position when the robot arrives
map: ../maps/office_wing.yaml
duration_s: 100.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [14.0, 0.0], [14.0, 12.0], [22.0, 12.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: lookalike_at_lop
    path: [[14.6, 2.2]]
    height_m: 1.68
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [110, 90, 65]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
