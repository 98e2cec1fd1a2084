# Issue 13, session 22 confirmation (written after oncoming_refusal_s and narrow_gate_rivals were tuned on
# fresh21_ident_oncoming_late and identity_fresh_lookalike_ahead and frozen in 9705bd7; committed before its first
# episode). A look-alike (an off-white shirt, near-navy trousers, 2 cm shorter) comes out of the east branch at the
# north end, turns south and walks down the north corridor's WEST side, towards the robot, while the target walks
# north up its middle: they pass each other head-on a few metres past corner 1, where the robot loses the target at
# the corner or is still looking for it; the look-alike then walks on south past the corner and away.
name: fresh22_ident_oncoming_west
description: A look-alike comes down the west side of the north corridor from its far end and passes the target head-on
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
  - id: oncoming_west
    path: [[10.5, 14.0], [5.2, 14.0], [5.2, -9.0]]
    speed_mps: 0.9
    start_delay_s: 2.0
    height_m: 1.70
    shirt_rgb: [238, 238, 232]
    trouser_rgb: [34, 38, 64]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
