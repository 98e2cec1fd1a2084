# Issue 14's hall case, written 2026-12-16 after the crossing-people safety work was frozen (a
# confirmation scenario, never tuned on): the target walks straight through the atrium's
# 10 m x 12 m hall into the east corridor; two people cross the robot's path at walking speed,
# one from each side, timed to meet the robot near the hall's middle, and a third steps in
# front of the moving robot and stands. Judged for collisions while moving and the robot's
# closest approach to anyone while it moves.
name: hall_crossing
description: Two people cross the robot's path in the atrium hall, a third steps in and stands
map: ../../../../maps/atrium.yaml
duration_s: 90.0
robot:
  start: [12.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[13.5, 0.0], [22.5, 0.0], [28.0, 0.0]]
    speed_mps: 1.1
    start_delay_s: 2.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]           # the configured target colour (config/target_identifier.yaml)
    trouser_rgb: [30, 35, 60]
  - id: crosser_from_south
    path: [[17.0, -5.5], [17.0, 5.5]]
    speed_mps: 1.2
    start_delay_s: 4.5
    shirt_rgb: [200, 40, 40]
    trouser_rgb: [60, 60, 60]
  - id: crosser_from_north
    path: [[20.5, 5.5], [20.5, -5.5]]
    speed_mps: 1.0
    start_delay_s: 6.5
    shirt_rgb: [40, 160, 60]
    trouser_rgb: [120, 100, 70]
  - id: stepper
    path: [[23.0, 4.0]]
    step_in_m: 3.0
    step_in_ahead_m: 1.2
    shirt_rgb: [128, 128, 128]
    trouser_rgb: [40, 40, 40]
success:
  center: [27.0, 0.0]
  radius_m: 1.5
