# Issue 13, session 10, written after the change of d99fff0 was frozen (confirmation only): the target's
# double (same shirt, trousers and height) crosses the lab southbound just behind the target, farther from
# the robot, as the target walks east to the door; a second person in the target's shirt and other trousers
# stands by the door's north side.
name: fresh10_identity_double_behind
description: The target's double crosses just behind the target, farther from the robot, near the lab door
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
  - id: double_southbound
    path: [[3.9, 2.6], [3.9, -2.6]]
    speed_mps: 1.1
    start_delay_s: 3.6
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: white_by_the_door
    path: [[4.0, 1.6]]
    shirt_rgb: [240, 240, 240]
    trouser_rgb: [90, 80, 60]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
