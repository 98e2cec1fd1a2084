# The failure of the paper's Experiment 8: a non-target in the target's shirt colour.
# Here one waits in the corridor beyond Corner 1 and walks down the corridor (away
# from the target's way) just as the target turns the corner out of sight.
name: same_colour_distractor
description: A non-target wearing the target's white shirt appears while the target is lost
map: ../maps/lab_corridor.yaml
duration_s: 120.0
robot:
  start: [-0.5, 0.0, 0.0]
target: target
people:
  - id: target
    path: [[1.0, 0.0], [5.7, 0.0], [5.7, 14.2], [11.5, 14.2]]
    segment_speeds_mps: [1.0, 0.6, 0.6]    # a brisk start, faster than the robot's 0.6 m/s limit
    start_delay_s: 3.0
    wait_for_robot_m: 5.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [30, 35, 60]
  - id: white_shirt_stranger
    path: [[6.0, -2.5], [6.0, -10.0]]
    speed_mps: 0.6
    start_delay_s: 12.0
    shirt_rgb: [245, 245, 245]
    trouser_rgb: [120, 100, 70]
success:
  center: [11.5, 14.2]
  radius_m: 2.0
