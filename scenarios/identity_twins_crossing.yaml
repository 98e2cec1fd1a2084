# Issue 13: two people in the target's white shirt cross the lab between the robot and
# the target, one each way; the first is the target's double (same shirt, same trousers,
# same height), the second differs only in the trousers. Where each of them is (and is
# heading) is all that tells the double from the target.
name: identity_twins_crossing
description: Two people in the target's shirt (one its exact double) cross between the robot and the target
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
  - id: double_northbound
    path: [[3.3, -2.6], [3.3, 2.6]]
    speed_mps: 1.0
    start_delay_s: 3.2
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: twin_southbound
    path: [[3.9, 2.6], [3.9, -2.6]]
    speed_mps: 0.9
    start_delay_s: 3.6
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [110, 95, 70]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
