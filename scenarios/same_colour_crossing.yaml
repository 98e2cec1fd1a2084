# Past the paper: a non-target in the target's white shirt crosses the lab between the
# target and the robot; the identifier must keep to the target (position and height gates).
name: same_colour_crossing
description: A same-coloured non-target crosses the target's path in the lab
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: white_shirt_crosser
    path: [[3.8, -2.7], [3.8, 2.7]]
    speed_mps: 0.7
    start_delay_s: 6.5
    height_m: 1.62                          # a shorter person: the height gate can tell them apart
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [120, 100, 70]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
