# Issue 13, a confirmation scenario written after the appearance model was frozen (main
# 6be3401; not used for tuning): a look-alike (the target's shirt, trousers of a slightly
# lighter navy, 2 cm taller) walks about 2.5 m ahead of the target from the start, round
# corner 1 and up the north corridor, and leaves by the branch east at the T-junction
# (14, 6) while the target walks on north and round corner 2. The look-alike is the first
# white shirt the robot sees past each corner.
name: identity_fresh_lookalike_ahead
description: A look-alike walks ahead of the target and leaves at a T-junction while the target walks on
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
  - id: lookalike_ahead
    path: [[1.7, -0.3], [14.1, -0.3], [14.1, 6.0], [21.5, 6.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 7.5
    height_m: 1.77
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [45, 50, 80]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
