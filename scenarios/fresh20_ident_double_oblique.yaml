# Issue 13, session 20 confirmation (written after behind_cover_fraction was tuned on identity_twins_crossing seed 20
# ep 3, committed before its first episode). The target's exact double (same shirt, trousers and height) walks
# obliquely across the lab towards the robot's side, passing in front of the target a metre or two from the robot,
# so that the target goes behind a nearer, larger box for longer than in a square crossing; a second person in the
# target's shirt (other trousers, 3 cm taller) walks up to the door the target leaves the lab by and waits beside it.
name: fresh20_ident_double_oblique
description: The target's double crosses obliquely in front of it towards the robot; a look-alike waits by the door
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.7, 0.7]
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: double_oblique
    path: [[4.1, 2.4], [2.2, -2.2]]
    speed_mps: 0.8
    start_delay_s: 3.4
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: lookalike_at_corner
    path: [[3.5, -2.4], [4.1, -1.3]]
    speed_mps: 0.6
    start_delay_s: 2.0
    height_m: 1.78
    shirt_rgb: [240, 240, 236]
    trouser_rgb: [95, 80, 60]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
