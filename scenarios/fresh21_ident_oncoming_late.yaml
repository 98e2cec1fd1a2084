# Issue 13, session 21 confirmation (written after follow_others_by_motion was tuned on identity_fresh_oncoming_twin
# seed 20 eps 0 and 21, committed before its first episode). A person in an off-white shirt close to the target's,
# near-navy trousers and 3 cm taller, walks south down the north corridor's east side, slower and later than
# oncoming_twin's twin: they meet the target head-on a metre or two past corner 1, after the target has turned north,
# while the robot is coming round the corner or looking for it, then walk on south past the corner and away.
name: fresh21_ident_oncoming_late
description: A look-alike comes down the north corridor and meets the target head-on just after it turns the corner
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
  - id: oncoming_late
    path: [[6.3, 10.5], [6.3, -9.0]]
    speed_mps: 0.8
    height_m: 1.75
    shirt_rgb: [240, 240, 236]
    trouser_rgb: [36, 40, 62]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
