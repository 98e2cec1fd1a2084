# Issue 13: a look-alike (the target's shirt, near-black trousers, 3 cm shorter) walks
# beside the target from the start, round corner 1 on its outer side, and leaves by the
# branch east at the T-junction (14, 6) while the target walks on north and round
# corner 2. The look-alike waits for the robot as the target does (patience: waits).
name: identity_lookalike_junction
description: A look-alike walks beside the target and leaves at a T-junction while the target walks on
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
  - id: lookalike
    path: [[-0.6, -0.45], [14.45, -0.45], [14.45, 6.0], [21.5, 6.0]]
    speed_mps: 1.0
    start_delay_s: 3.0
    wait_for_robot_m: 5.5
    height_m: 1.72
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [28, 28, 32]
success:
  center: [22.0, 12.0]
  radius_m: 2.0
