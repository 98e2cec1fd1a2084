# A long fast path with three corners: 44 m round the service loop at a brisk pace
# (1.2 m/s when the walkers wait; natural walkers draw their own 1.0-1.3 m/s).
name: long_fast_loop
description: A long fast walk with three corners
map: ../maps/service_loop.yaml
duration_s: 120.0
robot:
  start: [11.0, 3.0, 0.0]
target: target
people:
  - id: target
    path: [[12.5, 3.0], [19.0, 3.0], [19.0, 19.0], [7.0, 19.0], [7.0, 10.0]]
    speed_mps: 1.2
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [7.0, 10.0]
  radius_m: 2.0
