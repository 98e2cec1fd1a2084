# Issue 13, session 19 confirmation (written after the view-change hold and unlocated_when_nobody_alike were tuned,
# committed before its first episode). A look-alike (the target's shirt, near-black trousers, 2 cm shorter) comes out
# of the east branch at the T-junction (14, 6) and walks north up the target's corridor a few metres ahead of it,
# turning east at corner 2 just before the target does and stopping past the corner, beside the target's way:
# the target turns (its side view) with a person in its shirt in view ahead, and passes that person at the end.
name: fresh19_ident_double_ahead
description: A look-alike joins from the branch ahead of the target, turns corner 2 first and stands past it
map: ../maps/office_wing.yaml
duration_s: 110.0
robot:
  start: [-2.0, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[-0.8, 0.0], [1.0, 0.3], [13.6, 0.3], [13.6, 12.0], [22.0, 12.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: double_from_branch
    path: [[20.5, 6.0], [14.3, 6.0], [14.3, 12.4], [18.5, 12.5]]
    speed_mps: 1.0
    start_delay_s: 15.0
    height_m: 1.73
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [40, 40, 45]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
