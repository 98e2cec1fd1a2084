# A hall with three exits: the target crosses the atrium diagonally and leaves by the
# north exit, not the east one straight ahead of the corridor nor the south one.
name: hall_three_exits
description: The target crosses a hall and leaves by one of its three exits
map: ../maps/atrium.yaml
duration_s: 90.0
robot:
  start: [6.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[7.2, 0.0], [14.0, 0.0], [18.8, 4.5], [18.8, 12.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [18.8, 11.0]
  radius_m: 2.0
