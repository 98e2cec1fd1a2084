# A hall with three exits: the target enters the atrium, turns right at once and leaves
# by the south exit beside the entrance, not by the east one straight ahead of the
# corridor nor the north one.
name: hall_three_exits
description: The target enters a hall and leaves at once by the side exit, one of three
map: ../maps/atrium.yaml
duration_s: 90.0
robot:
  start: [6.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[7.2, 0.0], [14.5, 0.0], [15.4, -4.5], [15.4, -10.5]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [15.4, -9.5]
  radius_m: 2.0
