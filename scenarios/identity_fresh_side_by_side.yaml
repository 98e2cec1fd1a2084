# Issue 13, written after the ambiguity fix of session 6 (a look-alike's track id taken for the
# target's), for confirmation only: a look-alike (the target's shirt, near-black trousers, 2 cm
# shorter) walks 0.5 m beside the target out of the lab and round corner 1 on its inner side, then
# stops in the corridor (5.2, 6.0) while the target walks on north past it and round corner 2.
# The look-alike waits for the robot as the target does (patience: waits).
name: identity_fresh_side_by_side
description: A look-alike walks beside the target round the first corner and stops in the corridor as the target walks on past it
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
  - id: lookalike
    path: [[1.0, -0.5], [5.2, -0.5], [5.2, 6.0]]
    segment_speeds_mps: [1.0, 0.6]
    start_delay_s: 3.0
    wait_for_robot_m: 5.5
    height_m: 1.73
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 30, 36]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
