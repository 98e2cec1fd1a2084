# Issue 13, a confirmation scenario written after the appearance model was frozen (main
# 6be3401; not used for tuning): a person in the target's white shirt, in near-navy trousers
# and 3 cm taller, walks south down the corridor the target is about to turn into. Only where
# they are (and the trousers' shade) tells them apart.
#
# Rewritten 2026-12-16 (session 5; no model change was made from its episodes). As first
# written, the twin passed the target out of view, came round the corner and crossed the room
# through the doorway (4.6, -0.7..0.8) where the robot stood at the LOP: simulated walkers do
# not avoid the robot, so it walked into the standing robot in every one of the 10 episodes
# (5 per model, 6be3401), and no episode could be a judge's success. Now it comes down the
# corridor's east side (x 6.3, clear of the target's x 5.7 and of the doorway) and meets the
# target at the corner in the robot's view, at the moment of the loss, then walks on south
# down the corridor, away from both: the robot never has to share a doorway with it.
name: identity_fresh_oncoming_twin
description: A person in the target's shirt and near-identical trousers comes down the corridor and meets the target at the corner as it turns out of view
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
    path: [[6.3, 7.5], [6.3, -9.0]]
    speed_mps: 1.0
    height_m: 1.78
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [38, 40, 58]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
