# Issue 13, a confirmation scenario written after the appearance model was frozen (main
# 6be3401; not used for tuning): while the target walks north up the corridor round the
# corner, a person in its white shirt, in near-navy trousers and 3 cm taller, walks south
# down the same corridor, passes the target out of the robot's view and comes round the
# corner towards the robot, then crosses the room. Only where they are (and the trousers'
# shade) tells them apart.
name: identity_fresh_oncoming_twin
description: A person in the target's shirt and near-identical trousers comes down the corridor and round the corner during the loss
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
  - id: oncoming_twin
    path: [[5.0, 13.5], [5.0, -0.3], [1.0, -0.3], [-1.5, 1.0]]
    speed_mps: 1.0
    height_m: 1.78
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [38, 40, 58]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
