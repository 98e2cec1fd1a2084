# An S-bend: two corners 3 m apart (left at (9, 0), right at (9, 3)), then on east.
# The target is out of view again before the robot has recovered from the first.
name: s_bend
description: Two corners 3 m apart, left then right
map: ../maps/service_loop.yaml
duration_s: 80.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [9.0, 0.0], [9.0, 3.0], [17.0, 3.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [17.0, 3.0]
  radius_m: 2.0
