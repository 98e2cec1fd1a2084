# Issue 13, session 10, written after the change of d99fff0 was frozen (confirmation only): in the
# corridor the target's double (same shirt, trousers and height) comes from the lab behind the robot's
# side and overtakes the target on its right, passing close in front of the robot's view of it, then walks
# on north to the corridor's end while the target turns east at corner 2.
name: fresh10_identity_double_overtakes
description: The target's double overtakes the target in the corridor and walks on past corner 2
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
  - id: double_overtaking
    path: [[6.2, -1.0], [6.2, 15.0]]
    speed_mps: 1.0
    start_delay_s: 12.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
